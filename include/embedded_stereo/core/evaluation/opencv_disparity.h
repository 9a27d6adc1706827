// Runs an OpenCV stereo matcher (the StereoBM and StereoSGBM anchors) and converts its output
// to the core's float disparity convention.
#pragma once

#include <opencv2/calib3d.hpp>
#include <opencv2/core.hpp>

#include "embedded_stereo/core/status.h"

namespace embedded_stereo {

// Calls matcher.compute(left, right) into `fixed_point` (OpenCV's 1/16 px CV_16S, reused) and
// writes `disparity` in pixels (CV_32FC1), NaN where OpenCV marks a pixel invalid (below
// min_disparity). OpenCV exceptions become an error Status prefixed with `name`.
Status computeOpenCvDisparity(cv::StereoMatcher& matcher, const char* name, const cv::Mat& left,
                              const cv::Mat& right, int min_disparity, cv::Mat* fixed_point,
                              cv::Mat* disparity);

}  // namespace embedded_stereo
