#include "embedded_stereo/core/confidence/confidence_checks.h"

#include "embedded_stereo/core/row_dispatch.h"

namespace embedded_stereo {

Status TextureCheck::checkEvidence(const MatchingEvidence& e) const {
  return checkEvidencePlane(e.texture, "texture", e.size(), CV_32FC1, name());
}

namespace {

EMBEDDED_STEREO_ROW_CLONES
int textureRow(const float* __restrict variance, const uint8_t* __restrict m,
               uint8_t* __restrict k, float* __restrict sc, int cols, float min_variance) {
  int failed = 0;
  // Branch-free so that the compiler vectorises it.
  for (int x = 0; x < cols; ++x) {
    const float v = variance[x];
    const int pass = v >= min_variance;  // false for NaN (window outside the image)
    const int fail = m[x] & (pass ^ 1);
    failed += fail;
    k[x] = static_cast<uint8_t>(k[x] & (fail ^ 1));
    // v / (v + t^2) where it passes (and t > 0), else 1; written without float ?:, which
    // blocks vectorisation under trapping math.
    const float use = static_cast<float>(pass & (min_variance > 0.0f));
    const float ratio = v / (v + min_variance + (1.0f - use));
    sc[x] *= 1.0f + use * (ratio - 1.0f);
  }
  return failed;
}

}  // namespace

int TextureCheck::evaluateRow(const MatchingEvidence& e, int y, const uint8_t* matched,
                              uint8_t* keep, float* score) const {
  return textureRow(e.texture.ptr<float>(y), matched, keep, score, e.texture.cols,
                    static_cast<float>(threshold_ * threshold_));
}

}  // namespace embedded_stereo
