#include "embedded_stereo/core/confidence/confidence_checks.h"

#include <algorithm>
#include <cmath>

#include "embedded_stereo/core/row_dispatch.h"

namespace embedded_stereo {

Status CostThresholdCheck::checkEvidence(const MatchingEvidence& e) const {
  if (e.window_size < 1) {
    return Status::Error("the cost_threshold check needs the evidence's window_size (got " +
                         std::to_string(e.window_size) + ")");
  }
  return checkEvidencePlane(e.best_cost, "best_cost", e.size(), CV_32SC1, name());
}

namespace {

// score = clamp((high - cost) * inv_span, 0, 1), or 1 when inv_span is 0.
EMBEDDED_STEREO_ROW_CLONES
int costThresholdRow(const Cost* __restrict cost, const uint8_t* __restrict m,
                     uint8_t* __restrict k, float* __restrict sc, int cols, Cost low_cost,
                     Cost high_cost, float high, float inv_span) {
  const float flat = inv_span > 0.0f ? 0.0f : 1.0f;
  int failed = 0;
  // Branch-free so that the compiler vectorises it.
  for (int x = 0; x < cols; ++x) {
    const Cost c = cost[x];
    const int fail = m[x] & ((c < low_cost) | (c > high_cost));
    failed += fail;
    k[x] = static_cast<uint8_t>(k[x] & (fail ^ 1));
    const float s = (high - static_cast<float>(c)) * inv_span + flat;
    sc[x] *= std::min(1.0f, std::max(0.0f, s));
  }
  return failed;
}

}  // namespace

int CostThresholdCheck::evaluateRow(const MatchingEvidence& e, int y, const uint8_t* matched,
                                    uint8_t* keep, float* score) const {
  const double area = static_cast<double>(e.window_size) * e.window_size;
  const double low = low_ * area, high = high_ * area;
  const CostThresholds t = costThresholds(low_, high_, e.window_size);
  const float span = static_cast<float>(high - low);
  const float inv_span = span > 0.0f ? 1.0f / span : 0.0f;
  return costThresholdRow(e.best_cost.ptr<Cost>(y), matched, keep, score, e.best_cost.cols,
                          t.low, t.high, static_cast<float>(high), inv_span);
}

CostThresholds costThresholds(double low_per_pixel, double high_per_pixel, int window_size) {
  const double area = static_cast<double>(window_size) * window_size;
  const double low = low_per_pixel * area, high = high_per_pixel * area;
  CostThresholds t;
  t.low = static_cast<Cost>(std::max(std::ceil(low - 1e-6), -2147483647.0));
  t.high = static_cast<Cost>(std::min(std::floor(high + 1e-6), 2147483646.0));
  return t;
}

}  // namespace embedded_stereo
