#include "embedded_stereo/core/confidence/confidence_checks.h"

#include <cstdlib>

#include "embedded_stereo/core/row_dispatch.h"

namespace embedded_stereo {

Status SecondBestCheck::checkEvidence(const MatchingEvidence& e) const {
  Status s = checkEvidencePlane(e.best_disparity, "best_disparity", e.size(), CV_16SC1, name());
  if (s.ok()) {
    s = checkEvidencePlane(e.second_disparity, "second_disparity", e.size(), CV_16SC1, name());
  }
  return s;
}

namespace {

EMBEDDED_STEREO_ROW_CLONES
int secondBestRow(const int16_t* __restrict best, const int16_t* __restrict second,
                  const uint8_t* __restrict m, uint8_t* __restrict k, float* __restrict sc,
                  int cols, int max_distance) {
  const float inv = 1.0f / static_cast<float>(max_distance + 1);
  int failed = 0;
  // Branch-free so that the compiler vectorises it.
  for (int x = 0; x < cols; ++x) {
    const int has_second = second[x] != kInvalidDisparity16;  // else no second candidate
    const int distance = std::abs(static_cast<int>(second[x]) - best[x]);
    const int fail = m[x] & has_second & (distance > max_distance);
    failed += fail;
    k[x] = static_cast<uint8_t>(k[x] & (fail ^ 1));
    // (Select written as arithmetic: float ?: blocks vectorisation under trapping math.)
    sc[x] *= 1.0f - static_cast<float>(has_second * distance) * inv;
  }
  return failed;
}

}  // namespace

int SecondBestCheck::evaluateRow(const MatchingEvidence& e, int y, const uint8_t* matched,
                                 uint8_t* keep, float* score) const {
  return secondBestRow(e.best_disparity.ptr<int16_t>(y), e.second_disparity.ptr<int16_t>(y),
                       matched, keep, score, e.best_disparity.cols, max_distance_);
}

}  // namespace embedded_stereo
