// Disparity maps on disk: .pfm (float pixels, invalid = +inf, Middlebury convention) and .png
// (uint16 = disparity x 256, invalid = 0, KITTI convention).
#pragma once

#include <string>

#include <opencv2/core.hpp>

#include "embedded_stereo/core/status.h"

namespace embedded_stereo {
namespace tools {

// Scale of 16-bit PNG disparities: stored value = round(disparity * kPngDisparityScale).
constexpr double kPngDisparityScale = 256.0;

// Writes a CV_32FC1 disparity (pixels, NaN or inf = invalid) by the file's extension.
// In .png, disparities that 16 bits cannot hold (<= 0 or >= 256 pixels) are written as 0
// (invalid); `unrepresentable` (optional) counts them.
Status writeDisparityFile(const std::string& path, const cv::Mat& disparity,
                          int* unrepresentable = nullptr);

// Reads a disparity file written as above back into CV_32FC1 pixels with NaN for invalid.
Status readDisparityFile(const std::string& path, cv::Mat* disparity);

// True if the path ends in an extension writeDisparityFile() knows (.pfm, .png).
bool isDisparityFileName(const std::string& path);

}  // namespace tools
}  // namespace embedded_stereo
