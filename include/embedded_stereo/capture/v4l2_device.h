// One V4L2 capture device with mmap streaming (Linux videodev2 API, no libv4l): format and
// frame rate by request, driver buffers mapped once, frames dequeued with a timeout and
// returned to the driver after use. ROS-free; used by the v4l2 and side_by_side sources.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "embedded_stereo/capture/frame_decoder.h"
#include "embedded_stereo/core/status.h"

namespace embedded_stereo {

struct V4l2DeviceSettings {
  std::string path;           // /dev/videoN
  int width = 640, height = 480;  // pixels; the driver must accept them exactly
  double rate = 30.0;         // frames per second requested (VIDIOC_S_PARM), 0 = driver default
  PixelFormat format = PixelFormat::kYuyv;
  std::string bayer_pattern = "grbg";  // for PixelFormat::kBayer: which 8-bit Bayer fourcc
  int buffers = 4;            // driver buffers requested, 2..32
};

// One dequeued frame: a driver buffer, valid until requeue().
struct V4l2Buffer {
  int index = -1;
  const uint8_t* data = nullptr;
  size_t bytes = 0;            // bytes used
  size_t bytes_per_line = 0;   // row stride (0 for compressed formats)
  int64_t stamp_ns = 0;        // capture time, wall clock (driver timestamp mapped)
  uint32_t sequence = 0;       // driver's frame counter
};

// Waits until `fd` is readable, up to `timeout_s`. Errors: timeout ("no frame ... within"),
// and the device gone (POLLERR, POLLHUP, POLLNVAL: unplugged, closed). `path` names it.
Status waitForFrame(int fd, double timeout_s, const std::string& path);

class V4l2Device {
 public:
  V4l2Device() = default;
  V4l2Device(const V4l2Device&) = delete;
  V4l2Device& operator=(const V4l2Device&) = delete;
  ~V4l2Device() { close(); }

  // Opens the device, checks it is a streaming video capture device (VIDIOC_QUERYCAP), sets
  // the format (VIDIOC_S_FMT; a driver that changes the size or pixel format is refused) and
  // the rate (VIDIOC_S_PARM, where the driver supports it), maps the buffers and starts
  // streaming. A clear error for each step that fails; everything is released on failure.
  Status open(const V4l2DeviceSettings& settings);
  // Waits up to `timeout_s` for a frame and dequeues the newest one ready (older ready
  // frames go back to the driver, so a slow reader gets fresh frames). ENODEV or a poll error:
  // "device ... went away".
  Status dequeue(double timeout_s, V4l2Buffer* buffer);
  // Returns a dequeued buffer to the driver.
  Status requeue(const V4l2Buffer& buffer);
  // Stops streaming, unmaps the buffers and closes the device; safe to call twice.
  void close();

  bool isOpen() const { return fd_ >= 0; }
  const std::string& path() const { return settings_.path; }
  double rate() const { return rate_; }  // frame rate the driver reports, 0 if unknown
  size_t bytesPerLine() const { return bytes_per_line_; }

 private:
  Status fail(const std::string& message);
  // One VIDIOC_DQBUF; `*ready` false when no buffer is ready (EAGAIN).
  Status dequeueOne(V4l2Buffer* buffer, bool* ready);

  V4l2DeviceSettings settings_;
  int fd_ = -1;
  bool streaming_ = false;
  struct Mapping {
    void* start = nullptr;
    size_t length = 0;
  };
  std::vector<Mapping> mappings_;
  size_t bytes_per_line_ = 0;
  double rate_ = 0.0;
};

}  // namespace embedded_stereo
