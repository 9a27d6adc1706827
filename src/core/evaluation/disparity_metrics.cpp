#include "embedded_stereo/core/evaluation/disparity_metrics.h"

#include <cmath>

#include "embedded_stereo/core/evaluation/evaluation_input.h"

namespace embedded_stereo {

Status evaluateDisparity(const cv::Mat& disparity, const cv::Mat& ground_truth,
                         const cv::Mat& mask, double bad_threshold, DisparityMetrics* metrics) {
  if (metrics == nullptr) return Status::Error("evaluateDisparity: metrics must not be null");
  const Status input = checkEvaluationInput(disparity, ground_truth, mask);
  if (!input.ok()) return input;
  if (!(bad_threshold >= 0.0)) return Status::Error("bad-pixel threshold must be >= 0 pixels");

  DisparityMetrics m;
  double sum_abs = 0.0, sum_sq = 0.0;
  for (int y = 0; y < disparity.rows; ++y) {
    const float* d = disparity.ptr<float>(y);
    const float* gt = ground_truth.ptr<float>(y);
    const uchar* in_mask = mask.empty() ? nullptr : mask.ptr<uchar>(y);
    for (int x = 0; x < disparity.cols; ++x) {
      if (in_mask != nullptr && in_mask[x] != 255) continue;
      if (!isKnownGroundTruth(gt[x])) continue;
      ++m.evaluated;
      if (!std::isfinite(d[x])) continue;
      ++m.valid;
      const double error = std::abs(static_cast<double>(d[x]) - gt[x]);
      if (error > bad_threshold) ++m.bad;
      if (isD1Bad(error, gt[x])) ++m.d1_bad;
      sum_abs += error;
      sum_sq += error * error;
    }
  }
  if (m.evaluated > 0) {
    m.density = static_cast<double>(m.valid) / m.evaluated;
    m.bad_or_missing_rate = static_cast<double>(m.bad + m.evaluated - m.valid) / m.evaluated;
    m.d1_or_missing_rate = static_cast<double>(m.d1_bad + m.evaluated - m.valid) / m.evaluated;
  }
  if (m.valid > 0) {
    m.bad_rate = static_cast<double>(m.bad) / m.valid;
    m.d1_rate = static_cast<double>(m.d1_bad) / m.valid;
    m.mean_abs_error = sum_abs / m.valid;
    m.rms_error = std::sqrt(sum_sq / m.valid);
  }
  *metrics = m;
  return Status::Ok();
}

}  // namespace embedded_stereo
