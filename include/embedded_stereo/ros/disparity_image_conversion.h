// Float pixel disparity -> stereo_msgs/DisparityImage, the one place where the principal-point
// offset cx_l - cx_r is applied (through core toGeometricDisparity()).
#pragma once

#include <opencv2/core.hpp>
#include <std_msgs/Header.h>
#include <stereo_msgs/DisparityImage.h>

#include "embedded_stereo/core/status.h"
#include "embedded_stereo/ros/stereo_geometry.h"

namespace embedded_stereo {

// Search range and precision of the disparity being converted (pixel disparities).
struct DisparityRange {
  int min_disparity = 0;    // smallest searched pixel disparity
  int disparity_range = 1;  // number of searched disparities
  bool subpixel = false;    // true: precision 1 / kSubpixelScale pixel, else 1 pixel
};

// Fills `message` from `pixel_disparity` (CV_32FC1 pixel disparities x_l - x_r, NaN invalid,
// of geometry.size):
//  - image: 32FC1 geometric disparities d - (cx_l - cx_r), NaN where invalid;
//  - f = geometry.fx, T = geometry.baseline;
//  - valid_window: bounding box of the valid output pixels (all zero if there is none);
//  - min/max_disparity: the searched range, geometric;
//  - delta_d: 1 / kSubpixelScale when subpixel, else 1.
// `header` goes to message.header and message.image.header. Fails on a wrong type or size.
Status toDisparityImage(const cv::Mat& pixel_disparity, const StereoGeometry& geometry,
                        const DisparityRange& range, const std_msgs::Header& header,
                        stereo_msgs::DisparityImage* message);

// Header (no copy) of message.image as CV_32FC1 geometric disparities, checked for encoding
// 32FC1, step and data size. `message` must outlive `disparity`.
Status viewDisparityImage(const stereo_msgs::DisparityImage& message, cv::Mat* disparity);

}  // namespace embedded_stereo
