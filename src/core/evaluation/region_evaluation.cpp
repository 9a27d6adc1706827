#include "embedded_stereo/core/evaluation/region_evaluation.h"

#include <cmath>

namespace embedded_stereo {

const DisparityMetrics& RegionEvaluation::at(double threshold) const {
  for (size_t i = 0; i < kBadPixelThresholds.size(); ++i) {
    if (std::abs(kBadPixelThresholds[i] - threshold) < 1e-9) return at_threshold[i];
  }
  return at_threshold[1];
}

Status evaluateRegion(const cv::Mat& disparity, const cv::Mat& ground_truth, const cv::Mat& mask,
                      RegionEvaluation* evaluation) {
  if (evaluation == nullptr) return Status::Error("evaluateRegion: evaluation must not be null");
  RegionEvaluation e;
  for (size_t i = 0; i < kBadPixelThresholds.size(); ++i) {
    const Status s =
        evaluateDisparity(disparity, ground_truth, mask, kBadPixelThresholds[i], &e.at_threshold[i]);
    if (!s.ok()) return s;
  }
  const Status s = computeThesisErrorTotals(disparity, ground_truth, mask, &e.thesis);
  if (!s.ok()) return s;
  *evaluation = e;
  return Status::Ok();
}

}  // namespace embedded_stereo
