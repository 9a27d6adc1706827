#include "embedded_stereo/core/confidence/confidence_checks.h"

#include "embedded_stereo/core/row_dispatch.h"

namespace embedded_stereo {

Status UniquenessCheck::checkEvidence(const MatchingEvidence& e) const {
  Status s = checkEvidencePlane(e.best_cost, "best_cost", e.size(), CV_32SC1, name());
  if (s.ok()) s = checkEvidencePlane(e.second_cost, "second_cost", e.size(), CV_32SC1, name());
  return s;
}

namespace {

EMBEDDED_STEREO_ROW_CLONES
int uniquenessRow(const Cost* __restrict best, const Cost* __restrict second,
                  const uint8_t* __restrict m, uint8_t* __restrict k, float* __restrict sc,
                  int cols, double factor) {
  int failed = 0;
  // Branch-free so that the compiler vectorises it. The products are integers below 2^53 (costs
  // below 2^31 times a factor below 2^16), so double arithmetic is exact.
  for (int x = 0; x < cols; ++x) {
    const float b = static_cast<float>(best[x]);
    const int has_second = second[x] != kMaxCost;
    const int fail = m[x] & has_second &
                     (static_cast<double>(second[x]) * kUniquenessRatioOne < static_cast<double>(best[x]) * factor);
    failed += fail;
    k[x] = static_cast<uint8_t>(k[x] & (fail ^ 1));
    // Relative gap 1 - best / second, in [0, 1] for passing pixels (second >= best).
    // (Selects written as arithmetic: float ?: blocks vectorisation under trapping math.)
    const float positive = static_cast<float>(second[x] > 0);
    const float gap = positive * (1.0f - b / static_cast<float>(second[x] + (second[x] == 0)));
    sc[x] *= 1.0f + static_cast<float>(has_second) * (gap - 1.0f);
  }
  return failed;
}

}  // namespace

int UniquenessCheck::evaluateRow(const MatchingEvidence& e, int y, const uint8_t* matched,
                                 uint8_t* keep, float* score) const {
  return uniquenessRow(e.best_cost.ptr<Cost>(y), e.second_cost.ptr<Cost>(y), matched, keep, score,
                       e.best_cost.cols, static_cast<double>(kUniquenessRatioOne + uniquenessRatioSteps(ratio_)));
}

}  // namespace embedded_stereo
