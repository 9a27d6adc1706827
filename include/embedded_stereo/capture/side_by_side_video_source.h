// The `files` source for a side-by-side video (left half | right half of each frame), read
// with cv::VideoCapture (OpenCV's own MJPEG AVI reader first, then any other backend),
// played at a rate, looped or once. Views are ROIs of the decoded frame (no copy); stamps are
// the wall time of delivery.
#pragma once

#include <string>

#include <opencv2/videoio.hpp>

#include "embedded_stereo/capture/playback_pacer.h"
#include "embedded_stereo/capture/stereo_source.h"
#include "embedded_stereo/capture/stereo_source_options.h"

namespace embedded_stereo {

class SideBySideVideoSource : public StereoSource {
 public:
  // Uses video, rate and loop of `options`.
  explicit SideBySideVideoSource(const StereoSourceOptions& options) : options_(options) {}

  // Opens the video and reads its first frame (an odd width is refused).
  Status open() override;
  // The next frame split into bgr8 views, paced at `rate`.
  Status grab(double timeout_s, StereoFrame* frame) override;
  void close() override;
  std::string describe() const override { return "files (side-by-side video) " + options_.video; }
  StereoSourceStatistics statistics() const override { return statistics_; }
  bool finished() const override { return finished_; }
  bool recorded() const override { return true; }

 private:
  Status openCapture();
  // Reads the next frame into frame_; at the end, reopens when looping.
  Status readFrame();

  StereoSourceOptions options_;
  cv::VideoCapture capture_;
  cv::Mat frame_;
  bool pending_ = false;  // frame_ holds a frame read by open() not delivered yet
  bool finished_ = false;
  PlaybackPacer pacer_;
  StereoSourceStatistics statistics_;
};

}  // namespace embedded_stereo
