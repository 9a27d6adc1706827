// Quality of a disparity map against ground truth: density and bad-pixel rates over a region
// (Middlebury v2 definitions, S&S 2002, and KITTI 2015's D1), shared by the quality tests and
// the evaluation tool.
#pragma once

#include <opencv2/core.hpp>

#include "embedded_stereo/core/status.h"

namespace embedded_stereo {

// Counts and rates over the evaluated pixels: those inside the mask whose ground truth is known.
// Rates are fractions in [0, 1]; errors are in pixels.
struct DisparityMetrics {
  int evaluated = 0;  // pixels in the mask with known ground truth
  int valid = 0;      // of those, pixels with a valid (finite) disparity
  int bad = 0;        // of the valid ones, pixels with |d - gt| > bad_threshold
  // valid / evaluated (0 when nothing is evaluated).
  double density = 0.0;
  // bad / valid: the error rate of what the matcher claims (0 when nothing is valid).
  double bad_rate = 0.0;
  // (bad + evaluated - valid) / evaluated: Middlebury v2 rate, a missing pixel counts as bad.
  double bad_or_missing_rate = 0.0;
  // KITTI 2015's D1 (Menze and Geiger 2015): a valid pixel is D1-bad when |d - gt| > 3 px AND
  // |d - gt| > 5 % of gt. Independent of bad_threshold; always computed.
  int d1_bad = 0;  // of the valid ones, pixels that are D1-bad
  // d1_bad / valid: D1 among the valid pixels (0 when nothing is valid).
  double d1_rate = 0.0;
  // (d1_bad + evaluated - valid) / evaluated: D1 with a missing pixel counted as bad (KITTI's
  // "all" rate on a dense map; 0 when nothing is evaluated).
  double d1_or_missing_rate = 0.0;
  // Mean and root-mean-square of |d - gt| over the valid evaluated pixels, pixels.
  double mean_abs_error = 0.0;
  double rms_error = 0.0;
};

// Evaluates `disparity` (CV_32FC1, pixels, NaN/inf = invalid) against `ground_truth`
// (CV_32FC1, pixels, <= 0 = unknown) over `mask` (CV_8UC1, pixels equal to 255 are evaluated
// as in the Middlebury masks, where disc.png's 128 means "not in this region"; an empty mask
// evaluates every pixel). A pixel is bad when |d - gt| > bad_threshold (pixels, >= 0); the D1
// counts use their own fixed thresholds (isD1Bad).
// Fails with the reason on mismatched sizes or types or a negative threshold.
// KITTI's D1 outlier test of one valid pixel: |d - gt| > 3 px and |d - gt| > 0.05 gt.
inline bool isD1Bad(double abs_error, double ground_truth) {
  return abs_error > 3.0 && abs_error > 0.05 * ground_truth;
}

Status evaluateDisparity(const cv::Mat& disparity, const cv::Mat& ground_truth,
                         const cv::Mat& mask, double bad_threshold, DisparityMetrics* metrics);

}  // namespace embedded_stereo
