#include "fpga_camera.h"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <ctime>
#include <thread>

#include "fletcher32.h"
#include "pixel_words.h"

namespace embedded_stereo {
namespace fpga {
namespace {

int64_t wallNowNs() {
  timespec t{};
  clock_gettime(CLOCK_REALTIME, &t);
  return static_cast<int64_t>(t.tv_sec) * 1000000000 + t.tv_nsec;
}

constexpr uint16_t kCommandBits = static_cast<uint16_t>(~bits::CAMERA_CONTROL_IRQ_ENABLE);

// Registers of buffer `b`.
uint32_t sequenceRegister(int b) { return b == 0 ? reg::CAMERA_SEQUENCE_0 : reg::CAMERA_SEQUENCE_1; }
uint32_t leftStampRegister(int b) { return b == 0 ? reg::CAMERA_LEFT_STAMP_0_LO : reg::CAMERA_LEFT_STAMP_1_LO; }
uint32_t rightStampRegister(int b) { return b == 0 ? reg::CAMERA_RIGHT_STAMP_0_LO : reg::CAMERA_RIGHT_STAMP_1_LO; }
uint16_t readyBit(int b) { return b == 0 ? bits::CAMERA_STATUS_READY_0 : bits::CAMERA_STATUS_READY_1; }
uint16_t releaseBit(int b) { return b == 0 ? bits::CAMERA_CONTROL_RELEASE_0 : bits::CAMERA_CONTROL_RELEASE_1; }

}  // namespace

std::string cameraErrorText(uint16_t code) {
  switch (code) {
    case error::NO_CAMERA: return "NO_CAMERA (the device has no camera interfaces)";
    case error::BAD_CAMERA_FORMAT: return "BAD_CAMERA_FORMAT (a pixel format the interfaces do not have)";
    case error::SIGNAL_LOST: return "SIGNAL_LOST (the cameras stopped delivering: no frame start for " +
                                    std::to_string(camera::kSignalTimeoutCycles / timing::kLogicClockHz).substr(0, 4) + " s)";
    case error::FRAME_SIZE: return "FRAME_SIZE (a camera delivers frames of another size than configured)";
    case error::BAD_GEOMETRY: return "BAD_GEOMETRY (CAMERA_WIDTH, CAMERA_HEIGHT or CAMERA_BUFFERS out of range)";
    case error::BAD_MEMORY: return "BAD_MEMORY (the frame buffers leave the SRAM)";
  }
  return "error code " + std::to_string(code);
}

Status FpgaCamera::open(const std::string& device, double timeout_s) {
  close();
  if (!(timeout_s > 0)) return Status::Error("camera command timeout must be > 0 s");
  std::unique_ptr<DeviceLink> link;
  Status s = openDeviceLink(device, &link);
  if (!s.ok()) return s;
  DeviceMemory m = link->memory();
  deviceBarrier();
  char text[200];
  if (m.read(reg::IDENTITY_MAGIC) != kMagic) {
    std::snprintf(text, sizeof(text), "%s is not the stereo device: IDENTITY_MAGIC 0x%04x, not 0x%04x", device.c_str(),
                  m.read(reg::IDENTITY_MAGIC), kMagic);
    return Status::Error(text);
  }
  if (m.read(reg::IDENTITY_VERSION) != kVersion) {
    return Status::Error(device + " has interface version " + std::to_string(m.read(reg::IDENTITY_VERSION)) +
                         "; this driver speaks " + std::to_string(kVersion));
  }
  const uint16_t caps = m.read(reg::CAPABILITIES);
  const uint16_t both = bits::CAPABILITIES_CAMERA_LEFT | bits::CAPABILITIES_CAMERA_RIGHT;
  if ((caps & both) != both) {
    return Status::Error(device + " has no stereo camera interfaces (CAPABILITIES.CAMERA_LEFT " +
                         std::to_string((caps & bits::CAPABILITIES_CAMERA_LEFT) ? 1 : 0) + ", CAMERA_RIGHT " +
                         std::to_string((caps & bits::CAPABILITIES_CAMERA_RIGHT) ? 1 : 0) + ")");
  }
  if (m.read(reg::LIMIT_CAMERA_MAX_WIDTH) != camera::kMaxWidth ||
      m.read(reg::LIMIT_CAMERA_MAX_HEIGHT) != camera::kMaxHeight) {
    return Status::Error(device + " reports camera limits other than hw/registers.yaml's");
  }
  link_ = std::move(link);
  timeout_s_ = timeout_s;
  s = command(bits::CAMERA_CONTROL_STOP | bits::CAMERA_CONTROL_RELEASE_0 | bits::CAMERA_CONTROL_RELEASE_1);
  if (!s.ok()) link_.reset();
  return s;
}

void FpgaCamera::close() {
  if (!link_) return;
  if (command(bits::CAMERA_CONTROL_STOP | bits::CAMERA_CONTROL_RELEASE_0 | bits::CAMERA_CONTROL_RELEASE_1).ok()) {
    DeviceMemory m = link_->memory();
    m.write(reg::CAMERA_BUFFERS, 0);  // the SRAM is the core's again
  }
  link_.reset();
  layout_ = CameraLayout();
  held_buffer_ = -1;
}

Status FpgaCamera::command(uint16_t command_bits) {
  const Status s = settle();
  if (!s.ok()) return s;
  DeviceMemory m = link_->memory();
  m.write(reg::CAMERA_CONTROL, static_cast<uint16_t>(command_bits | bits::CAMERA_CONTROL_IRQ_ENABLE));
  if (!link_->notifyControlWrite()) return Status::Error("nobody serves " + link_->name() + " any more");
  return Status::Ok();
}

Status FpgaCamera::settle() {
  if (!link_) return Status::Error("no camera device open");
  DeviceMemory m = link_->memory();
  const auto started = std::chrono::steady_clock::now();
  const auto deadline = started + std::chrono::duration<double>(timeout_s_);
  auto kicked = started;
  while (m.read(reg::CAMERA_CONTROL) & kCommandBits) {  // the last command not taken yet
    const auto now = std::chrono::steady_clock::now();
    if (now > deadline) {
      char text[160];
      std::snprintf(text, sizeof(text), " does not take camera commands (CAMERA_CONTROL still 0x%04x after %.2f s)",
                    m.read(reg::CAMERA_CONTROL), timeout_s_);
      return Status::Error(link_->name() + text);
    }
    // Announced again every 10 ms: a device that went away meanwhile says so.
    if (now - kicked > std::chrono::milliseconds(10)) {
      kicked = now;
      if (!link_->notifyControlWrite()) return Status::Error("nobody serves " + link_->name() + " any more");
    }
    std::this_thread::sleep_for(std::chrono::microseconds(50));
  }
  deviceBarrier();
  return Status::Ok();
}

Status FpgaCamera::configure(int width, int height, int buffers) {
  if (!link_) return Status::Error("no camera device open");
  DeviceMemory m = link_->memory();
  if (m.read(reg::CAMERA_STATUS) & bits::CAMERA_STATUS_RUNNING) return Status::Error("stop capture before configuring");
  const std::string size = std::to_string(width) + "x" + std::to_string(height);
  if (width < camera::kMinWidth || width > m.read(reg::LIMIT_CAMERA_MAX_WIDTH) || height < camera::kMinHeight ||
      height > m.read(reg::LIMIT_CAMERA_MAX_HEIGHT)) {
    return Status::Error("camera frames of " + size + ": the FPGA's camera interfaces take " +
                         std::to_string(camera::kMinWidth) + ".." + std::to_string(camera::kMaxWidth) + " x " +
                         std::to_string(camera::kMinHeight) + ".." + std::to_string(camera::kMaxHeight) + " pixels");
  }
  if (buffers < 0 || buffers > camera::kMaxBuffers) {
    return Status::Error("camera frame buffers: 1, 2 or 0 (as many as fit), not " + std::to_string(buffers));
  }
  const CameraLayout layout = CameraLayout::of(width, height, buffers);
  if (layout.buffers == 0) {
    if (buffers == 0) buffers = 1;
    const uint32_t most_rows = kSramWords / (2u * buffers * (rowWords(width) + camera::kLineChecksumWords));
    return Status::Error("camera frames of " + size + " " + (buffers == 2 ? "double" : "single") + " buffered need " +
                         std::to_string(2ull * buffers * camera::frameWords(width, height)) +
                         " SRAM words, the SRAM has " + std::to_string(kSramWords) +
                         (buffers == 2 ? ": use one buffer, or at most " : ": at most ") + std::to_string(width) + "x" +
                         std::to_string(most_rows));
  }
  layout_ = layout;
  buffers = layout.buffers;
  m.write(reg::CAMERA_WIDTH, static_cast<uint16_t>(width));
  m.write(reg::CAMERA_HEIGHT, static_cast<uint16_t>(height));
  m.write(reg::CAMERA_FORMAT, 0);
  m.write32(reg::CAMERA_BASE_LO, layout_.base);
  m.write(reg::CAMERA_BUFFERS, static_cast<uint16_t>(buffers));
  deviceBarrier();
  return Status::Ok();
}

CameraLayout CameraLayout::of(int width, int height, int buffers) {
  CameraLayout l;
  l.width = width;
  l.height = height;
  l.frame_words = camera::frameWords(width, height);
  l.buffers = buffers == 0 ? (4ull * l.frame_words <= kSramWords ? 2 : 1) : buffers;
  if (2ull * l.buffers * l.frame_words > kSramWords) {
    l.buffers = 0;
    return l;
  }
  l.base = kSramWords - l.words();  // the top of the SRAM: the core's bands start at 0
  return l;
}

Status FpgaCamera::start() {
  if (!link_) return Status::Error("no camera device open");
  if (layout_.buffers == 0) return Status::Error("configure the camera geometry before start");
  link_->drainCameraInterrupts();
  clock_.reset();
  counters_ = CameraCounters();
  last_sequence_ = -1;
  held_buffer_ = -1;
  dropped_at_start_ = link_->memory().read(reg::CAMERA_PAIRS_DROPPED);
  Status s = command(bits::CAMERA_CONTROL_STOP | bits::CAMERA_CONTROL_RELEASE_0 | bits::CAMERA_CONTROL_RELEASE_1);
  if (s.ok()) s = command(bits::CAMERA_CONTROL_START);
  if (!s.ok()) return s;
  if (!(s = settle()).ok()) return s;  // taken: STATUS tells whether it runs
  const uint16_t status = link_->memory().read(reg::CAMERA_STATUS);
  if (status & bits::CAMERA_STATUS_ERROR) {
    return Status::Error(link_->name() + " refused to start the cameras: " +
                         cameraErrorText((status & bits::CAMERA_STATUS_ERROR_CODE) >> bits::CAMERA_STATUS_ERROR_CODE_SHIFT));
  }
  return Status::Ok();
}

Status FpgaCamera::stop() {
  held_buffer_ = -1;
  return command(bits::CAMERA_CONTROL_STOP | bits::CAMERA_CONTROL_RELEASE_0 | bits::CAMERA_CONTROL_RELEASE_1);
}

Status FpgaCamera::latchClock() {
  // The narrowest of a few brackets (a busy or descheduled device side widens one).
  int64_t best = -1;
  for (int i = 0; i < 4; ++i) {
    Status s = settle();
    const int64_t before = wallNowNs();
    if (s.ok()) s = command(bits::CAMERA_CONTROL_LATCH_CLOCK);
    if (s.ok()) s = settle();  // LATCH_CLOCK taken
    const int64_t after = wallNowNs();
    if (!s.ok()) return s;
    deviceBarrier();
    if (best < 0 || after - before < best) {
      best = after - before;
      clock_.anchor(link_->memory().read32(reg::CAMERA_CLOCK_LO), before, after);
    }
  }
  return Status::Ok();
}

Status FpgaCamera::holdPair(double timeout_s, CameraPair* pair, FramePair* frames) {
  if (!link_) return Status::Error("no camera device open");
  if (layout_.buffers == 0) return Status::Error("configure and start the cameras before reading pairs");
  if (holding()) {
    const Status s = releaseHeld();
    if (!s.ok()) return s;
  }
  DeviceMemory m = link_->memory();
  const Status settled = settle();  // the last pair's release taken: its READY bit is clear
  if (!settled.ok()) return settled;
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  int buffer = -1;
  bool waited_out = false;  // the link waited the whole time: STATUS is looked at once more
  while (buffer < 0) {
    deviceBarrier();
    const uint16_t status = m.read(reg::CAMERA_STATUS);
    if (status & bits::CAMERA_STATUS_ERROR) {
      return Status::Error("the cameras of " + link_->name() + " failed: " +
                           cameraErrorText((status & bits::CAMERA_STATUS_ERROR_CODE) >> bits::CAMERA_STATUS_ERROR_CODE_SHIFT));
    }
    const int newest = (status & bits::CAMERA_STATUS_NEWEST) ? 1 : 0;
    if (status & readyBit(newest)) {
      buffer = newest;
      const int older = 1 - newest;
      if (layout_.buffers == 2 && (status & readyBit(older))) {  // the host fell behind: the newest is what counts
        ++counters_.skipped;
        const Status s = command(releaseBit(older));
        if (!s.ok()) return s;
      }
      break;
    }
    if (status & readyBit(1 - newest)) {
      buffer = 1 - newest;
      break;
    }
    if (!(status & bits::CAMERA_STATUS_RUNNING)) {
      return Status::Error("the cameras of " + link_->name() + " are not capturing (start them)");
    }
    const double left_s = std::chrono::duration<double>(deadline - std::chrono::steady_clock::now()).count();
    if (left_s <= 0 || waited_out) {
      return Status::Error("no pair from the cameras of " + link_->name() + " within " + std::to_string(timeout_s) +
                           " s (" + std::to_string(counters_.pairs) + " read since start)");
    }
    switch (link_->waitCameraInterrupt(left_s)) {
      case WaitResult::kInterrupt: break;
      case WaitResult::kTimeout: waited_out = true; break;  // (the model's clock is virtual: its time, not the host's)
      case WaitResult::kGone: return Status::Error(link_->name() + " vanished while waiting for a camera pair");
    }
  }
  deviceBarrier();
  if (!clock_.anchored()) {
    const Status s = latchClock();
    if (!s.ok()) return s;
  }
  const uint16_t sequence = m.read(sequenceRegister(buffer));
  pair->sequence = last_sequence_ < 0 ? sequence
                                      : static_cast<uint64_t>(last_sequence_) + static_cast<uint16_t>(sequence - last_sequence_);
  last_sequence_ = static_cast<int64_t>(pair->sequence);
  pair->left_cycles = clock_.extend(m.read32(leftStampRegister(buffer)));
  pair->right_cycles = pair->left_cycles + static_cast<int32_t>(m.read32(rightStampRegister(buffer)) -
                                                                m.read32(leftStampRegister(buffer)));
  pair->left_stamp_ns = clock_.wallNs(pair->left_cycles);
  pair->right_stamp_ns = clock_.wallNs(pair->right_cycles);
  held_buffer_ = buffer;
  *frames = layout_.pair(buffer);
  return Status::Ok();
}

Status FpgaCamera::copyHeld(cv::Mat* left, cv::Mat* right, uint64_t* bus_words) {
  uint64_t words = 0;
  return copyHeldRows(0, layout_.height, left, right, bus_words ? bus_words : &words);
}

Status FpgaCamera::copyHeldRows(int first, int rows, cv::Mat* left, cv::Mat* right, uint64_t* bus_words) {
  if (!holding()) return Status::Error("no camera pair held");
  DeviceMemory m = link_->memory();
  const FramePair frames = layout_.pair(held_buffer_);
  const int W = layout_.width, H = layout_.height, words = rowWords(W);
  const int begin = std::max(first, 0), end = std::min(first + rows, H);
  left->create(H, W, CV_8UC1);
  right->create(H, W, CV_8UC1);
  cv::Mat* images[2] = {left, right};
  deviceBarrier();
  for (int v = 0; v < 2; ++v) {
    const uint16_t* frame = m.sram + frames.base[v];
    for (int y = begin; y < end; ++y) {
      Fletcher32 sum;
      sum.add(frame + y * words, words);
      if (sum.value() != frames.lineChecksum(m, v, y)) {
        return Status::Error("the " + std::string(v == 0 ? "left" : "right") + " frame in " + link_->name() +
                             "'s SRAM no longer holds what the camera wrote (line " + std::to_string(y) +
                             "'s checksum)");
      }
      unpackRow(frame + y * words, W, images[v]->ptr<uint8_t>(y));
    }
  }
  *bus_words += 2ull * std::max(end - begin, 0) * (words + camera::kLineChecksumWords);
  return Status::Ok();
}

Status FpgaCamera::releaseHeld() {
  if (!holding()) return Status::Ok();
  DeviceMemory m = link_->memory();
  deviceBarrier();  // the reads before the buffer is given back
  const int buffer = held_buffer_;
  held_buffer_ = -1;
  ++counters_.pairs;
  counters_.dropped_device = static_cast<uint16_t>(m.read(reg::CAMERA_PAIRS_DROPPED) - dropped_at_start_);
  return command(releaseBit(buffer));
}

Status FpgaCamera::readPair(double timeout_s, cv::Mat* left, cv::Mat* right, CameraPair* pair) {
  FramePair frames;
  Status s = holdPair(timeout_s, pair, &frames);
  if (!s.ok()) return s;
  s = copyHeld(left, right);
  const Status released = releaseHeld();
  return s.ok() ? released : s;
}

}  // namespace fpga
}  // namespace embedded_stereo
