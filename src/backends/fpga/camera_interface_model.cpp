#include "camera_interface_model.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "fletcher32.h"
#include "pixel_words.h"

namespace embedded_stereo {
namespace fpga {

void CameraInterfaceModel::powerUp() {
  memory_.write(reg::LIMIT_CAMERA_MAX_WIDTH, camera::kMaxWidth);
  memory_.write(reg::LIMIT_CAMERA_MAX_HEIGHT, camera::kMaxHeight);
  const CameraFeedSettings& s = feed_.settings();
  period_ = static_cast<uint64_t>(std::llround(timing::kLogicClockHz / s.rate_hz));
  skew_ = std::llround(s.skew_s * timing::kLogicClockHz);
  // The cameras free-run from power-up; the earlier one's first frame starts 1 ms in.
  phase_ = static_cast<uint64_t>(timing::kLogicClockHz / 1000) + static_cast<uint64_t>(std::max<int64_t>(-skew_, 0));
  now_ = 0;
  running_ = single_ = pair_open_ = false;
  frames_seen_ = 0;
}

uint64_t CameraInterfaceModel::leftStart(uint64_t frame) const { return phase_ + frame * period_; }
uint64_t CameraInterfaceModel::rightStart(uint64_t frame) const {
  return static_cast<uint64_t>(static_cast<int64_t>(leftStart(frame)) + skew_);
}

void CameraInterfaceModel::setStatus(uint16_t set, uint16_t clear) {
  memory_.write(reg::CAMERA_STATUS, static_cast<uint16_t>((memory_.read(reg::CAMERA_STATUS) & ~clear) | set));
}

uint16_t CameraInterfaceModel::refusal() const {
  if (!present()) return error::NO_CAMERA;
  if (memory_.read(reg::CAMERA_FORMAT) != 0 || !camera::kFormatGrey) return error::BAD_CAMERA_FORMAT;
  const int w = memory_.read(reg::CAMERA_WIDTH), h = memory_.read(reg::CAMERA_HEIGHT);
  const int buffers = memory_.read(reg::CAMERA_BUFFERS);
  if (w < camera::kMinWidth || w > camera::kMaxWidth || h < camera::kMinHeight || h > camera::kMaxHeight ||
      buffers < 1 || buffers > camera::kMaxBuffers) {
    return error::BAD_GEOMETRY;
  }
  const uint64_t end = static_cast<uint64_t>(memory_.read32(reg::CAMERA_BASE_LO)) +
                       2ull * buffers * camera::frameWords(w, h);
  if (end > kSramWords) return error::BAD_MEMORY;
  return error::NONE;
}

void CameraInterfaceModel::fail(uint16_t code, int* interrupts) {
  running_ = single_ = pair_open_ = false;
  setStatus(static_cast<uint16_t>(bits::CAMERA_STATUS_ERROR | (code << bits::CAMERA_STATUS_ERROR_CODE_SHIFT)),
            bits::CAMERA_STATUS_RUNNING | bits::CAMERA_STATUS_ERROR_CODE);
  memory_.write(reg::CAMERA_ERRORS, static_cast<uint16_t>(memory_.read(reg::CAMERA_ERRORS) + 1));
  if (memory_.read(reg::CAMERA_CONTROL) & bits::CAMERA_CONTROL_IRQ_ENABLE) ++*interrupts;
}

bool CameraInterfaceModel::onControl() {
  const uint16_t control = memory_.read(reg::CAMERA_CONTROL);
  int interrupts = 0;
  if (control & bits::CAMERA_CONTROL_LATCH_CLOCK) memory_.write32(reg::CAMERA_CLOCK_LO, static_cast<uint32_t>(now_));
  if (control & bits::CAMERA_CONTROL_RELEASE_0) setStatus(0, bits::CAMERA_STATUS_READY_0);
  if (control & bits::CAMERA_CONTROL_RELEASE_1) setStatus(0, bits::CAMERA_STATUS_READY_1);
  if (control & bits::CAMERA_CONTROL_STOP) {
    running_ = single_ = pair_open_ = false;
    setStatus(0, bits::CAMERA_STATUS_RUNNING | bits::CAMERA_STATUS_ERROR | bits::CAMERA_STATUS_ERROR_CODE);
  }
  if ((control & (bits::CAMERA_CONTROL_START | bits::CAMERA_CONTROL_SINGLE)) && !running_) {
    const uint16_t code = refusal();
    if (code != error::NONE) {
      fail(code, &interrupts);
    } else {
      running_ = true;
      single_ = !(control & bits::CAMERA_CONTROL_START);
      width_ = memory_.read(reg::CAMERA_WIDTH);
      height_ = memory_.read(reg::CAMERA_HEIGHT);
      buffers_ = memory_.read(reg::CAMERA_BUFFERS);
      base_ = memory_.read32(reg::CAMERA_BASE_LO);
      frame_words_ = camera::frameWords(width_, height_);
      // A camera's readout: W x H pixels at its pixel clock, shortened to fit the frame
      // period at high rates (the cameras' clock is set up for the rate).
      const double pixels = static_cast<double>(width_) * height_;
      const uint64_t fit = (period_ - static_cast<uint64_t>(std::llabs(skew_))) * 9 / 10;
      readout_ = std::min<uint64_t>(static_cast<uint64_t>(pixels * timing::kLogicClockHz / camera::kPixelClockHz), fit);
      // Capture begins at the next pair whose first pixel is still to come.
      frame_ = now_ <= pairStart(0) ? 0 : (now_ - pairStart(0) + period_ - 1) / period_;
      last_start_ = now_;
      next_buffer_ = 0;
      setStatus(bits::CAMERA_STATUS_RUNNING, bits::CAMERA_STATUS_ERROR | bits::CAMERA_STATUS_ERROR_CODE);
    }
  }
  // The command bits are taken last, once STATUS, the latched clock and the released buffers
  // show the command's effect (the driver reads them as soon as it sees the bits clear: with
  // the bits taken first, a host quicker than the device, as under qemu, read STATUS before
  // START had set RUNNING). IRQ_ENABLE stays as written.
  deviceBarrier();
  memory_.write(reg::CAMERA_CONTROL, control & bits::CAMERA_CONTROL_IRQ_ENABLE);
  deviceBarrier();
  return interrupts > 0;
}

uint64_t CameraInterfaceModel::nextEvent() const {
  if (!running_) return std::numeric_limits<uint64_t>::max();
  if (pair_open_) return pairEnd(frame_);
  if (silent()) return last_start_ + camera::kSignalTimeoutCycles;
  return pairStart(frame_);
}

void CameraInterfaceModel::beginPair(int* interrupts) {
  last_start_ = now_;
  ++frames_seen_;
  const cv::Size files = feed_.fileSize();
  if (feed_.fromFiles() && (files.width != width_ || files.height != height_)) {
    fail(error::FRAME_SIZE, interrupts);  // the camera's lines or frames are not as configured
    return;
  }
  // A free buffer, the one after the last written first (they alternate).
  const uint16_t status = memory_.read(reg::CAMERA_STATUS);
  pair_buffer_ = -1;
  for (int i = 0; i < buffers_ && pair_buffer_ < 0; ++i) {
    const int b = (next_buffer_ + i) % buffers_;
    if (!(status & (b == 0 ? bits::CAMERA_STATUS_READY_0 : bits::CAMERA_STATUS_READY_1))) pair_buffer_ = b;
  }
  if (pair_buffer_ < 0) {
    memory_.write(reg::CAMERA_PAIRS_DROPPED, static_cast<uint16_t>(memory_.read(reg::CAMERA_PAIRS_DROPPED) + 1));
  }
  pair_open_ = true;
}

void CameraInterfaceModel::endPair(int* interrupts) {
  pair_open_ = false;
  const uint64_t frame = frame_++;
  if (pair_buffer_ < 0) return;  // dropped: the pixels went nowhere
  const int b = pair_buffer_;
  next_buffer_ = (b + 1) % buffers_;
  for (int view = 0; view < 2; ++view) {
    const cv::Mat& image = feed_.frame(view, frame, width_, height_);
    uint16_t* words = memory_.sram + base_ + camera::frameOffset(b, view, frame_words_);
    uint16_t* sums = words + camera::lineChecksumOffset(width_, height_);
    for (int y = 0; y < height_; ++y) {
      uint16_t* line = words + y * rowWords(width_);
      packRow(image.ptr<uint8_t>(y), width_, line);
      // The line's checksum, summed as its words go out to the SRAM.
      Fletcher32 sum;
      sum.add(line, rowWords(width_));
      const uint32_t value = sum.value();
      sums[camera::kLineChecksumWords * y] = static_cast<uint16_t>(value & 0xFFFF);
      sums[camera::kLineChecksumWords * y + 1] = static_cast<uint16_t>(value >> 16);
    }
  }
  const uint32_t stamps = b == 0 ? reg::CAMERA_LEFT_STAMP_0_LO : reg::CAMERA_LEFT_STAMP_1_LO;
  memory_.write32(stamps, static_cast<uint32_t>(leftStart(frame)));
  memory_.write32(stamps + 2, static_cast<uint32_t>(rightStart(frame)));
  const uint16_t count = memory_.read(reg::CAMERA_FRAME_COUNT);
  memory_.write(b == 0 ? reg::CAMERA_SEQUENCE_0 : reg::CAMERA_SEQUENCE_1, count);
  memory_.write(reg::CAMERA_FRAME_COUNT, static_cast<uint16_t>(count + 1));
  if (single_) running_ = single_ = false;
  deviceBarrier();  // the pixels and stamps before READY
  setStatus(static_cast<uint16_t>((b == 0 ? bits::CAMERA_STATUS_READY_0 : bits::CAMERA_STATUS_READY_1) |
                                  (b == 1 ? bits::CAMERA_STATUS_NEWEST : 0)),
            static_cast<uint16_t>(bits::CAMERA_STATUS_NEWEST | (running_ ? 0 : bits::CAMERA_STATUS_RUNNING)));
  if (memory_.read(reg::CAMERA_CONTROL) & bits::CAMERA_CONTROL_IRQ_ENABLE) ++*interrupts;
}

int CameraInterfaceModel::advanceTo(uint64_t cycles) {
  int interrupts = 0;
  while (true) {
    const uint64_t next = nextEvent();
    if (next > cycles) break;
    now_ = std::max(now_, next);
    if (pair_open_) {
      endPair(&interrupts);
    } else if (silent()) {
      fail(error::SIGNAL_LOST, &interrupts);
    } else {
      beginPair(&interrupts);
    }
  }
  now_ = std::max(now_, cycles);
  deviceBarrier();
  return interrupts;
}

bool CameraInterfaceModel::overlapsFrameBuffers(uint32_t first, uint32_t words) const {
  const int buffers = memory_.read(reg::CAMERA_BUFFERS);
  if (buffers == 0 || words == 0) return false;
  const uint64_t base = memory_.read32(reg::CAMERA_BASE_LO);
  const uint64_t end = base + 2ull * buffers *
                                  camera::frameWords(memory_.read(reg::CAMERA_WIDTH), memory_.read(reg::CAMERA_HEIGHT));
  return first < end && base < static_cast<uint64_t>(first) + words;
}

}  // namespace fpga
}  // namespace embedded_stereo
