// A source of stereo pairs for the capture nodelet, without ROS: two V4L2 devices, one
// side-by-side device, image files or a video, or the FPGA's camera interfaces. Each source
// delivers decoded pairs (mono8, bgr8 or mono16) with the capture time of each view.
#pragma once

#include <cstdint>
#include <memory>
#include <string>

#include <opencv2/core.hpp>

#include "embedded_stereo/core/status.h"

namespace embedded_stereo {

struct StereoFrame {
  cv::Mat left, right;    // decoded views; may share one buffer (side by side), owned by the source
  std::string encoding;   // sensor_msgs encoding of both views: "mono8", "bgr8" or "mono16"
  // Capture times, nanoseconds since the Unix epoch (the drivers' buffer timestamps mapped to
  // wall time; file sources: their playback time). The pair's stamp is the mean of the two.
  int64_t left_stamp_ns = 0, right_stamp_ns = 0;
  uint64_t sequence = 0;  // pairs delivered since open, from 0
  int64_t stampNs() const { return left_stamp_ns / 2 + right_stamp_ns / 2 + (left_stamp_ns % 2 + right_stamp_ns % 2) / 2; }
  double skewMs() const { return double(right_stamp_ns - left_stamp_ns) * 1e-6; }
};

// Counters a source keeps for diagnostics.
struct StereoSourceStatistics {
  uint64_t delivered = 0;          // pairs returned by grab()
  uint64_t dropped_skew = 0;       // pairs dropped because |skew| > max_skew
  uint64_t decode_errors = 0;      // frames that could not be decoded (dropped)
  double last_skew_ms = 0.0;       // skew of the last delivered pair
  double max_abs_skew_ms = 0.0;    // largest |skew| among delivered pairs
};

class StereoSource {
 public:
  virtual ~StereoSource() = default;
  // Opens the device(s) / files and starts streaming. A clear error if it cannot (the
  // nodelet retries).
  virtual Status open() = 0;
  // Waits up to `timeout_s` for the next pair and decodes it into `frame` (its Mats may be
  // reused between calls: valid until the next grab). An error when nothing came in time or
  // the device went away (the nodelet closes, reports and retries).
  virtual Status grab(double timeout_s, StereoFrame* frame) = 0;
  // Stops streaming and releases the device(s); open() may be called again.
  virtual void close() = 0;
  // What the source reads, for messages: "v4l2 /dev/video0 + /dev/video1".
  virtual std::string describe() const = 0;
  virtual StereoSourceStatistics statistics() const = 0;
  // True once a source with an end (files without loop) has delivered its last pair; grab()
  // then fails until the next open(). Live sources never finish.
  virtual bool finished() const { return false; }
  // True for a recording (image files, a video), which plays at its own pace whenever it is
  // read: the nodelet holds its first pair until the pipeline is connected. A live camera
  // streams whether or not anyone is ready, and never waits.
  virtual bool recorded() const { return false; }
};

}  // namespace embedded_stereo
