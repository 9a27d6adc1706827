// The error totals of the thesis's tables (5-1, 5-2, 6-1 .. 6-3): Count, Sum and Sum of Squares
// of the disparity error in sixteenths of a pixel, over the pixels with known ground truth.
#pragma once

#include <cstdint>

#include <opencv2/core.hpp>

#include "embedded_stereo/core/status.h"

namespace embedded_stereo {

// Totals over the evaluated pixels (inside the mask, ground truth known).
//  - count: valid pixels whose error |d - gt| is at least 1 pixel (the thesis counts every
//    integer error >= 1; for integer d and gt this is every pixel with a non-zero error);
//  - sum, sum_squares: sum of e and of e^2 over those pixels, where e = round(16 |d - gt|)
//    (error in sixteenths of a pixel, the unit of the thesis's "Sum" columns; for integer
//    disparities and ground truth errors below 1 pixel are 0, so this equals the total over
//    every pixel);
//  - missing: evaluated pixels without a disparity (not in count; the thesis's maps are dense).
struct ThesisErrorTotals {
  int64_t evaluated = 0;
  int64_t count = 0;
  int64_t sum = 0;
  int64_t sum_squares = 0;
  int64_t missing = 0;

  ThesisErrorTotals& operator+=(const ThesisErrorTotals& o);
};

// Error of one pixel in sixteenths of a pixel, rounded: round(16 |d - gt|).
int64_t errorSixteenths(float disparity, float ground_truth);
// True when the thesis counts this error (|d - gt| >= 1 pixel).
inline bool isThesisError(float disparity, float ground_truth) {
  return errorSixteenths(disparity, ground_truth) >= 16;
}

// Totals of `disparity` (CV_32FC1 pixels, NaN = invalid) against `ground_truth` (CV_32FC1
// pixels, <= 0 or NaN = unknown) over `mask` (CV_8UC1, 255 = evaluated as in the Middlebury
// masks; empty = every
// pixel). Fails with the reason on mismatched sizes or types.
Status computeThesisErrorTotals(const cv::Mat& disparity, const cv::Mat& ground_truth,
                                const cv::Mat& mask, ThesisErrorTotals* totals);

}  // namespace embedded_stereo
