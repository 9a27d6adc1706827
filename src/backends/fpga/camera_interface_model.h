// The device model of the camera interface block (registers CAMERA_*, docs/fpga_interface.md):
// listens to the two cameras of a CameraFeed on the device clock, writes each pair into a free
// frame buffer in SRAM (two pixels a word, as the core's input bands), latches the cycle
// counter at each view's first pixel and raises the camera interrupt. Time is the device's
// logic clock in cycles since power-up; whoever owns the device advances it (the emulator
// process by the wall clock, the in-process model link virtually).
#pragma once

#include <cstdint>

#include "camera_feed.h"
#include "device_memory.h"

namespace embedded_stereo {
namespace fpga {

class CameraInterfaceModel {
 public:
  // `stop_after`: a fault, the cameras go silent after that many frames (0: never).
  CameraInterfaceModel(DeviceMemory memory, int stop_after) : memory_(memory), stop_after_(stop_after) {}
  // The cameras wired to it (before powerUp()).
  Status attach(const CameraFeedSettings& settings) { return feed_.load(settings); }
  bool present() const { return feed_.settings().present; }

  // Power-up state of its registers (the caller zeroed the region); time 0.
  void powerUp();
  // Takes the command bits of CAMERA_CONTROL at the current time; true if the camera
  // interrupt is to be raised (a refused START).
  bool onControl();
  // Runs the cameras up to `cycles` (not before the current time); returns the number of
  // camera interrupts raised on the way.
  int advanceTo(uint64_t cycles);
  // The device time of the next thing the block does (a frame start or end, the signal
  // watchdog), or UINT64_MAX when it waits for nothing.
  uint64_t nextEvent() const;
  uint64_t now() const { return now_; }

  // Whether SRAM words [first, first + words) overlap the frame buffers (CAMERA_BUFFERS > 0).
  bool overlapsFrameBuffers(uint32_t first, uint32_t words) const;

 private:
  uint16_t refusal() const;  // why START cannot run (error::NONE if it can)
  uint64_t leftStart(uint64_t frame) const;   // first pixel of the left camera's frame
  uint64_t rightStart(uint64_t frame) const;
  uint64_t pairStart(uint64_t frame) const { return std::min(leftStart(frame), rightStart(frame)); }
  uint64_t pairEnd(uint64_t frame) const { return std::max(leftStart(frame), rightStart(frame)) + readout_; }
  bool silent() const { return stop_after_ > 0 && frames_seen_ >= static_cast<uint64_t>(stop_after_); }
  void fail(uint16_t code, int* interrupts);
  void beginPair(int* interrupts);
  void endPair(int* interrupts);
  void setStatus(uint16_t set, uint16_t clear);

  DeviceMemory memory_;
  CameraFeed feed_;
  int stop_after_;
  uint64_t now_ = 0;
  uint64_t period_ = 0, readout_ = 0, phase_ = 0;  // cycles
  int64_t skew_ = 0;                              // cycles, right minus left
  bool running_ = false, single_ = false, pair_open_ = false;
  int pair_buffer_ = -1;       // the buffer the open pair goes to (-1: dropped)
  int next_buffer_ = 0;        // the buffer tried first for the next pair (they alternate)
  uint64_t frame_ = 0;         // the cameras' frame number of the next or open pair
  uint64_t frames_seen_ = 0;   // frames the cameras delivered while capturing (the stop fault)
  uint64_t last_start_ = 0;    // of the last frame start seen, or of START (the watchdog)
  // The geometry taken at START.
  int width_ = 0, height_ = 0, buffers_ = 0;
  uint32_t base_ = 0, frame_words_ = 0;
};

}  // namespace fpga
}  // namespace embedded_stereo
