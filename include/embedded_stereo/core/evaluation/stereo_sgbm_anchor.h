// OpenCV's StereoSGBM with the settings the issue fixes as the dense-quality anchor:
// MODE_SGBM_3WAY, block 5, P1 = 8 * 25, P2 = 32 * 25, uniqueness 10, speckle 100 / 2,
// disp12MaxDiff 1 (evaluation tool, quality tests).
#pragma once

#include <opencv2/calib3d.hpp>
#include <opencv2/core.hpp>

#include "embedded_stereo/core/status.h"

namespace embedded_stereo {

struct StereoSgbmOptions {
  int min_disparity = 0;       // pixels
  int disparity_range = 64;    // pixels, a positive multiple of 16
  int block_size = 5;          // odd, 1..11 pixels
  int p1 = 8 * 25;             // smoothness penalty for +-1 disparity changes (8 * block^2)
  int p2 = 32 * 25;            // penalty for larger changes (32 * block^2), > p1
  int uniqueness_ratio = 10;   // percent
  int speckle_window_size = 100;  // pixels, 0 = off
  int speckle_range = 2;       // pixels (OpenCV multiplies by 16 for SGBM)
  int disp12_max_diff = 1;     // pixels, < 0 = left-right check off
  int prefilter_cap = 63;      // OpenCV's default in the SGBM factory
  int mode = cv::StereoSGBM::MODE_SGBM_3WAY;
};

// Runs StereoSGBM and converts its output to float pixels (NaN = invalid: values below
// min_disparity * 16, as OpenCV marks them).
class StereoSgbmAnchor {
 public:
  StereoSgbmAnchor();
  // Checks ranges (the reason names the field); on error the previous options stay.
  Status setOptions(const StereoSgbmOptions& options);
  const StereoSgbmOptions& options() const { return options_; }
  // left_grey, right_grey: CV_8UC1 (or CV_8UC3), same size. disparity: CV_32FC1 pixels.
  Status compute(const cv::Mat& left_grey, const cv::Mat& right_grey, cv::Mat* disparity);

 private:
  StereoSgbmOptions options_;
  cv::Ptr<cv::StereoSGBM> matcher_;
  cv::Mat fixed_point_;
};

}  // namespace embedded_stereo
