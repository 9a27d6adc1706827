// The host driver of the FPGA's camera interfaces (registers CAMERA_*, docs/fpga_interface.md)
// over the same device links as the matching driver (uio:, shm:, model): open and probe,
// configure the geometry and the frame buffers in SRAM, start and stop, wait for a pair with
// a timeout (the link's camera interrupt), copy both frames out of SRAM into the caller's
// buffers, the device's stamps as wall time (device_clock.h).
#pragma once

#include <cstdint>
#include <memory>
#include <string>

#include <opencv2/core.hpp>

#include "device_clock.h"
#include "device_link.h"

namespace embedded_stereo {
namespace fpga {

// One pair as read out.
struct CameraPair {
  uint64_t sequence = 0;             // the device's pair number (CAMERA_SEQUENCE, extended to 64 bits)
  int64_t left_cycles = 0, right_cycles = 0;  // first-pixel stamps on the device clock (DeviceClock::extend)
  int64_t left_stamp_ns = 0, right_stamp_ns = 0;  // the same as wall time, ns since the Unix epoch
  int64_t skewNs() const { return DeviceClock::cyclesToNs(right_cycles - left_cycles); }  // right - left
};

// Counters since start().
struct CameraCounters {
  uint64_t pairs = 0;           // pairs read out
  uint64_t dropped_device = 0;  // pairs the device could not write: the host held every buffer (CAMERA_PAIRS_DROPPED)
  uint64_t skipped = 0;         // complete pairs released unread because a newer one was there
};

// What describes the frame buffers.
struct CameraLayout {
  int width = 0, height = 0, buffers = 0;
  uint32_t base = 0, frame_words = 0;  // SRAM word address of buffer 0's left frame; words a frame
  uint32_t words() const { return 2u * buffers * frame_words; }
  // Where buffer `b`'s pair lies.
  FramePair pair(int b) const {
    FramePair p;
    p.width = width;
    p.height = height;
    for (int v = 0; v < 2; ++v) p.base[v] = base + camera::frameOffset(b, v, frame_words);
    return p;
  }
  // The frame buffers of width x height pairs with `buffers` pairs (1, 2, or 0: two when they
  // fit the SRAM, else one) at the top of the SRAM; buffers 0 in the result when they do not fit.
  static CameraLayout of(int width, int height, int buffers = 0);
};

class FpgaCamera {
 public:
  ~FpgaCamera() { close(); }
  // Opens the device (device_link.h) and checks it: identity, version, both camera interfaces
  // (CAPABILITIES.CAMERA_LEFT, CAMERA_RIGHT), limits. `timeout_s` bounds each command's
  // acknowledgement.
  Status open(const std::string& device, double timeout_s);
  // Stops capture and gives the frame buffers' SRAM back to the core (CAMERA_BUFFERS 0).
  void close();
  bool isOpen() const { return link_ != nullptr; }
  std::string deviceName() const { return link_ ? link_->name() : ""; }

  // Grey frames of width x height from both cameras into `buffers` pairs of frame buffers
  // (1, 2, or 0: two when they fit the SRAM, else one) at the top of the SRAM. Refused with
  // the reason when the size is beyond the interfaces' limits or the buffers do not fit.
  Status configure(int width, int height, int buffers = 0);
  const CameraLayout& layout() const { return layout_; }

  // Starts capturing (continuously); the device clock is anchored again at the first pair.
  Status start();
  // Stops capturing (pairs not read are released).
  Status stop();

  // Waits up to `timeout_s` for a complete pair, copies the newest one into `left` and `right`
  // (8-bit grey, width x height: made so if they are not, else written in place) and releases
  // its buffer. An error when nothing came in time, capture failed on the device (the error
  // code named), or the device went away.
  Status readPair(double timeout_s, cv::Mat* left, cv::Mat* right, CameraPair* pair);

  // The pair in place: holdPair() waits as readPair() does for the newest pair but leaves it in
  // its frame buffer, held (the cameras write only the other buffer meanwhile), and says where
  // it lies, for the core to match there; copyHeld() copies it out as readPair() does, each
  // line checked against the camera interfaces' line checksum (an error naming the first line
  // the SRAM no longer holds as written); releaseHeld() gives the buffer back. holdPair()
  // releases a pair still held.
  Status holdPair(double timeout_s, CameraPair* pair, FramePair* frames);
  Status copyHeld(cv::Mat* left, cv::Mat* right, uint64_t* bus_words = nullptr);
  // Rows [first, first + rows) of both held frames (clamped to the frame) into the same rows
  // of `left` and `right` (made width x height if they are not), checked as copyHeld() does;
  // the 16-bit CPU bus words it took added to `bus_words` (copyHeld() too, when given).
  Status copyHeldRows(int first, int rows, cv::Mat* left, cv::Mat* right, uint64_t* bus_words);
  Status releaseHeld();
  bool holding() const { return held_buffer_ >= 0; }

  // The link, to share with the matching driver (FpgaDriver::open(link)): one device.
  std::shared_ptr<DeviceLink> link() const { return link_; }
  const CameraCounters& counters() const { return counters_; }
  const DeviceClock& clock() const { return clock_; }

 private:
  // Writes command bits to CAMERA_CONTROL (IRQ_ENABLE kept) once the last one was taken.
  Status command(uint16_t bits);
  // Returns once the last command was taken (its bits cleared by the device).
  Status settle();
  Status latchClock();

  std::shared_ptr<DeviceLink> link_;
  double timeout_s_ = 1.0;
  int held_buffer_ = -1;
  CameraLayout layout_;
  DeviceClock clock_;
  CameraCounters counters_;
  int64_t last_sequence_ = -1;
  uint16_t dropped_at_start_ = 0;
};

// The name of a CAMERA_STATUS.ERROR_CODE value, with what it means.
std::string cameraErrorText(uint16_t code);

}  // namespace fpga
}  // namespace embedded_stereo
