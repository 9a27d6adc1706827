// How well a confidence measure finds the errors of a disparity map (thesis Tables 6-2 and 6-3,
// and the sparsification curve of Hu & Mordohai 2012).
#pragma once

#include <cstdint>
#include <vector>

#include <opencv2/core.hpp>

#include "embedded_stereo/core/evaluation/thesis_error_totals.h"
#include "embedded_stereo/core/status.h"

namespace embedded_stereo {

// One row of thesis Table 6-2 for a low-confidence mask applied to an unfiltered map.
// Good / error as the thesis counts them: an error is |d - gt| >= 1 pixel.
struct ConfidenceDetection {
  int64_t evaluated = 0;     // pixels with known ground truth (in the mask) and a disparity
  int64_t marked = 0;        // of those, marked low confidence
  int64_t false_errors = 0;  // marked pixels that were good ("False Errors Count")
  ThesisErrorTotals detected;  // totals of the marked errors ("Errors Detected")
  ThesisErrorTotals missed;    // totals of the errors left unmarked
};

// `disparity`: CV_32FC1 pixels before the confidence check (NaN = no disparity, skipped);
// `low_confidence`: CV_8UC1, non-zero = marked; `ground_truth` CV_32FC1 pixels (<= 0 unknown);
// `mask`: CV_8UC1, 255 = evaluated, empty = all. Fails on mismatched sizes or types.
Status analyseConfidenceDetection(const cv::Mat& disparity, const cv::Mat& low_confidence,
                                  const cv::Mat& ground_truth, const cv::Mat& mask,
                                  ConfidenceDetection* detection);

// Error rate as pixels are kept in decreasing order of confidence.
struct SparsificationCurve {
  // Kept pixels as a fraction of the evaluated pixels (increasing; the last point is the
  // density of the map) and the fraction of the kept pixels with |d - gt| > bad_threshold.
  std::vector<double> density;
  std::vector<double> error_rate;
  // Area under error_rate over density from 0 (the first rate extended to density 0) to the
  // last point, trapezoid rule. Lower is better; compare curves that end at the same density.
  double area = 0.0;
  // The same area for an oracle that keeps the pixels in increasing order of true error: the
  // best any confidence can do on this map.
  double oracle_area = 0.0;
};

// `confidence`: CV_32FC1, higher = more trusted, NaN = pixel not output; pixels are kept from
// the most confident; pixels of equal confidence are kept together (the curve is interpolated
// linearly inside a group of ties, its expected value for a random order). `points` >= 2
// samples at equal steps of the kept count. Evaluated pixels: in `mask` (255), known gt.
Status computeSparsificationCurve(const cv::Mat& disparity, const cv::Mat& confidence,
                                  const cv::Mat& ground_truth, const cv::Mat& mask,
                                  double bad_threshold, int points, SparsificationCurve* curve);

// Mean error as a function of a per-pixel value (thesis Figures 6-8 / 6-10: the minimum SAD).
struct ErrorProfileBin {
  double value_low = 0.0, value_high = 0.0;  // range of the value in this bin
  int64_t pixels = 0;
  double mean_abs_error = 0.0;  // pixels
  double bad_rate = 0.0;        // fraction with |d - gt| >= 1 pixel
};

// Sorts the evaluated valid pixels by `value` (CV_32FC1, NaN skipped) into `bins` bins of equal
// pixel count (the thesis's "adaptive moving average"), each with its mean |d - gt|.
Status computeErrorProfile(const cv::Mat& disparity, const cv::Mat& value,
                           const cv::Mat& ground_truth, const cv::Mat& mask, int bins,
                           std::vector<ErrorProfileBin>* profile);

}  // namespace embedded_stereo
