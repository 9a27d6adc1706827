// OpenCV's StereoBM set up as stereo_image_proc's disparity nodelet runs it: the anchor our
// quality is measured against (quality tests, evaluation tool).
#pragma once

#include <opencv2/calib3d.hpp>
#include <opencv2/core.hpp>

#include "embedded_stereo/core/status.h"

namespace embedded_stereo {

// StereoBM parameters. Defaults are stereo_image_proc's (ROS noetic cfg/Disparity.cfg); the two
// it does not expose for StereoBM keep OpenCV's defaults (prefilter type, disp12MaxDiff).
struct StereoBmOptions {
  int prefilter_size = 9;            // normalisation window, pixels, odd 5..255
  int prefilter_cap = 31;            // clamp of the prefiltered values, 1..63
  int correlation_window_size = 15;  // SAD window side, pixels, odd 5..255
  int min_disparity = 0;             // pixels
  int disparity_range = 64;          // pixels, a positive multiple of 16
  int uniqueness_ratio = 15;         // percent, >= 0
  int texture_threshold = 10;        // StereoBM's texture sum, >= 0
  int speckle_size = 100;            // pixels, 0 = speckle filter off
  // Passed to StereoBM as stereo_image_proc does, so it applies to the 1/16-pixel values.
  int speckle_range = 4;
  int prefilter_type = cv::StereoBM::PREFILTER_XSOBEL;  // OpenCV's default
  int disp12_max_diff = -1;                             // -1 = left-right check off
};

// Runs StereoBM and converts its output to float pixel disparities (NaN = invalid) like
// stereo_image_proc: d = value / 16, values below min_disparity * 16 are invalid. Buffers are
// kept between calls.
class StereoBmAnchor {
 public:
  StereoBmAnchor();

  // Checks the ranges above (the reason names the field); on error the previous options stay.
  Status setOptions(const StereoBmOptions& options);
  const StereoBmOptions& options() const { return options_; }

  // left_grey, right_grey: CV_8UC1 of the same size, at least the window in each dimension.
  // disparity: CV_32FC1 pixels, NaN where StereoBM found none.
  Status compute(const cv::Mat& left_grey, const cv::Mat& right_grey, cv::Mat* disparity);

 private:
  StereoBmOptions options_;
  cv::Ptr<cv::StereoBM> matcher_;
  cv::Mat fixed_point_;  // StereoBM's CV_16S output, 1/16 pixel
};

}  // namespace embedded_stereo
