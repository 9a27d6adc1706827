// The two cameras wired to the emulated device (thesis 2.6: COMedia C3038 boards on the
// FPGA's camera connectors), as the device model sees them: free-running at a rate, the right
// camera's frames starting `skew` after the left's, each frame's pixels from image files or a
// moving test pattern. What the camera interface block (camera_interface_model.h) listens to.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "embedded_stereo/core/status.h"

namespace embedded_stereo {
namespace fpga {

// How the cameras are set up (fpga_emulator's --camera-* options, the model link's
// "camera-*:" specs).
struct CameraFeedSettings {
  bool present = true;       // false: no cameras wired (CAPABILITIES.CAMERA_LEFT/RIGHT clear)
  std::string left_glob;     // grey image files of the left camera, sorted by name; empty: the test pattern
  std::string right_glob;    // the same for the right camera (as many files as the left)
  double rate_hz = 30.0;     // frames per second of both cameras, 1..50
  double skew_s = 0.0;       // the right camera's frame start minus the left's, seconds, |skew| < a third of the period

  // Adds one setting given as "camera-left:GLOB", "camera-right:GLOB", "camera-rate:HZ",
  // "camera-skew-us:US" or "cameras:none". An error naming the problem otherwise (ranges are
  // check()'s, once all are given).
  Status add(const std::string& spec);
  // Whether `spec` is one of the forms add() takes (by its name).
  static bool isCameraSpec(const std::string& spec);
  // Ranges and the pairing of the two globs' files.
  Status check() const;
};

// The test pattern of camera `view` (0 left, 1 right) at frame `frame`, width x height grey
// into `out` (reallocated only when the size changes): blocky texture moving 2 pixels a frame
// to the left; the right view is the left shifted so that every pixel has disparity
// kTestPatternDisparity.
constexpr int kTestPatternDisparity = 8;
void renderTestPattern(int view, uint64_t frame, int width, int height, cv::Mat* out);

class CameraFeed {
 public:
  // Reads the image files (grey, 8 bits) or prepares the pattern. An error when a glob matches
  // nothing, a file is unreadable, the two globs differ in count or a pair differs in size.
  Status load(const CameraFeedSettings& settings);
  const CameraFeedSettings& settings() const { return settings_; }
  bool fromFiles() const { return !left_.empty(); }
  // The size of the files' frames (0x0 for the pattern: it takes any size).
  cv::Size fileSize() const { return left_.empty() ? cv::Size() : left_[0].size(); }
  // Frame `frame` of view `view` at width x height: file frame % count, or the pattern
  // rendered into a buffer kept between calls. Valid until the next call.
  const cv::Mat& frame(int view, uint64_t frame, int width, int height);

 private:
  CameraFeedSettings settings_;
  std::vector<cv::Mat> left_, right_;
  cv::Mat pattern_[2];
};

}  // namespace fpga
}  // namespace embedded_stereo
