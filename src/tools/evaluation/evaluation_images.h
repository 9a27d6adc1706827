// Pictures and point clouds of the evaluation tool: disparity, error and confidence images
// (PNG) and the disparity as a PLY point cloud.
#pragma once

#include <string>

#include <opencv2/core.hpp>

#include "embedded_stereo/core/status.h"

namespace embedded_stereo {
namespace tools {

// Disparity (CV_32FC1 pixels, NaN invalid) as a BGR "jet" image: 0 = blue .. max_disparity =
// red; invalid pixels black.
cv::Mat disparityColourImage(const cv::Mat& disparity, double max_disparity);

// Error against ground truth as BGR: unknown ground truth black; no disparity blue; |e| < 1
// grey (darker the smaller); 1 <= |e| < 2 yellow; |e| >= 2 red (brighter the larger, full at 8).
cv::Mat errorColourImage(const cv::Mat& disparity, const cv::Mat& ground_truth);

// Confidence (CV_32FC1 in [0, 1]) as grey levels; filled pixels (CV_8UC1 mask, may be
// empty) purple; invalid (0) black.
cv::Mat confidenceImage(const cv::Mat& confidence, const cv::Mat& filled);

// Writes the valid disparities as a binary PLY point cloud (x y z float, red green blue
// uchar) reprojected with focal length `focal` pixels, baseline `baseline` (the unit of the
// points) and principal point at the image centre: Z = focal * baseline / d. Colours from
// `colour` (CV_8UC1 or CV_8UC3 BGR, same size). Pixels with d <= 0 are skipped.
Status writePointCloudPly(const std::string& path, const cv::Mat& disparity, const cv::Mat& colour,
                          double focal, double baseline);

// Writes `image` as PNG; fails naming the file.
Status writePng(const std::string& path, const cv::Mat& image);

}  // namespace tools
}  // namespace embedded_stereo
