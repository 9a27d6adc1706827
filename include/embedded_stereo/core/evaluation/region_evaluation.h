// Every metric of one disparity map over one region: the Middlebury v2 rates at the standard
// thresholds and the thesis's totals. One row of the evaluation tool's metrics table.
#pragma once

#include <array>

#include <opencv2/core.hpp>

#include "embedded_stereo/core/evaluation/disparity_metrics.h"
#include "embedded_stereo/core/evaluation/thesis_error_totals.h"
#include "embedded_stereo/core/status.h"

namespace embedded_stereo {

// Middlebury v2 bad-pixel thresholds, pixels.
constexpr std::array<double, 3> kBadPixelThresholds{0.5, 1.0, 2.0};

struct RegionEvaluation {
  // Metrics at kBadPixelThresholds[i] (density and mean error are the same in each).
  std::array<DisparityMetrics, 3> at_threshold;
  ThesisErrorTotals thesis;

  const DisparityMetrics& at(double threshold) const;  // threshold one of kBadPixelThresholds
  double density() const { return at_threshold[0].density; }
  double meanAbsError() const { return at_threshold[0].mean_abs_error; }
};

// Evaluates `disparity` against `ground_truth` over `mask` (conventions of evaluateDisparity:
// CV_32FC1 pixels, NaN invalid, gt <= 0 unknown, mask 255 = evaluated, empty = all).
Status evaluateRegion(const cv::Mat& disparity, const cv::Mat& ground_truth, const cv::Mat& mask,
                      RegionEvaluation* evaluation);

}  // namespace embedded_stereo
