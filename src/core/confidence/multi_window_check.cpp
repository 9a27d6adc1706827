#include "embedded_stereo/core/confidence/confidence_checks.h"

#include <algorithm>
#include <cstdlib>

#include "embedded_stereo/core/row_dispatch.h"

namespace embedded_stereo {

Status MultiWindowCheck::checkEvidence(const MatchingEvidence& e) const {
  Status s = checkEvidencePlane(e.best_disparity, "best_disparity", e.size(), CV_16SC1, name());
  if (s.ok()) {
    s = checkEvidencePlane(e.small_window_disparity, "small_window_disparity", e.size(),
                           CV_16SC1, name());
  }
  return s;
}

namespace {

EMBEDDED_STEREO_ROW_CLONES
int multiWindowRow(const int16_t* __restrict best, const int16_t* __restrict small,
                   const uint8_t* __restrict m, uint8_t* __restrict k, float* __restrict sc,
                   int cols, int max_diff) {
  const float inv = 1.0f / static_cast<float>(max_diff + 1);
  int failed = 0;
  // Branch-free so that the compiler vectorises it.
  for (int x = 0; x < cols; ++x) {
    const int diff = std::abs(small[x] - best[x]);  // > max_diff when small is invalid
    const int fail = m[x] & (diff > max_diff);
    failed += fail;
    k[x] = static_cast<uint8_t>(k[x] & (fail ^ 1));
    sc[x] *= 1.0f - static_cast<float>(std::min(diff, max_diff + 1)) * inv;
  }
  return failed;
}

}  // namespace

int MultiWindowCheck::evaluateRow(const MatchingEvidence& e, int y, const uint8_t* matched,
                                  uint8_t* keep, float* score) const {
  return multiWindowRow(e.best_disparity.ptr<int16_t>(y), e.small_window_disparity.ptr<int16_t>(y),
                        matched, keep, score, e.best_disparity.cols, max_diff_);
}

}  // namespace embedded_stereo
