#include "embedded_stereo/core/evaluation/thesis_error_totals.h"

#include <cmath>

#include "embedded_stereo/core/evaluation/evaluation_input.h"

namespace embedded_stereo {

ThesisErrorTotals& ThesisErrorTotals::operator+=(const ThesisErrorTotals& o) {
  evaluated += o.evaluated;
  count += o.count;
  sum += o.sum;
  sum_squares += o.sum_squares;
  missing += o.missing;
  return *this;
}

int64_t errorSixteenths(float disparity, float ground_truth) {
  return std::llround(16.0 * std::abs(static_cast<double>(disparity) - ground_truth));
}

Status computeThesisErrorTotals(const cv::Mat& disparity, const cv::Mat& ground_truth,
                                const cv::Mat& mask, ThesisErrorTotals* totals) {
  if (totals == nullptr) return Status::Error("computeThesisErrorTotals: totals must not be null");
  const Status input = checkEvaluationInput(disparity, ground_truth, mask);
  if (!input.ok()) return input;
  ThesisErrorTotals t;
  for (int y = 0; y < disparity.rows; ++y) {
    const float* d = disparity.ptr<float>(y);
    const float* gt = ground_truth.ptr<float>(y);
    const uchar* m = mask.empty() ? nullptr : mask.ptr<uchar>(y);
    for (int x = 0; x < disparity.cols; ++x) {
      if ((m != nullptr && m[x] != 255) || !isKnownGroundTruth(gt[x])) continue;
      ++t.evaluated;
      if (!std::isfinite(d[x])) {
        ++t.missing;
        continue;
      }
      const int64_t e = errorSixteenths(d[x], gt[x]);
      if (e < 16) continue;
      ++t.count;
      t.sum += e;
      t.sum_squares += e * e;
    }
  }
  *totals = t;
  return Status::Ok();
}

}  // namespace embedded_stereo
