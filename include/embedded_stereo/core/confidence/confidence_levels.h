// How the confidence image encodes measured, filled and invalid pixels (CV_32FC1 in [0, 1]).
#pragma once

namespace embedded_stereo {

// A kept (measured) pixel has confidence in [kMinMeasuredConfidence, 1]:
//   c = kMinMeasuredConfidence + (1 - kMinMeasuredConfidence) * q,
// q = product of the scores in [0, 1] of the enabled per-pixel checks (1 if none).
constexpr float kMinMeasuredConfidence = 1.0f / 64.0f;
// A pixel produced by the fill strategy has exactly this confidence (below every measured
// pixel, above invalid ones). The filter's filledMask() marks the same pixels.
constexpr float kFilledConfidence = 1.0f / 128.0f;
// An invalid pixel (no disparity in the output) has confidence exactly 0.
constexpr float kInvalidConfidence = 0.0f;

// True for the confidence value of a filled pixel.
inline bool isFilledConfidence(float c) { return c > 0.0f && c < kMinMeasuredConfidence; }
// True for the confidence value of a measured (kept) pixel.
inline bool isMeasuredConfidence(float c) { return c >= kMinMeasuredConfidence; }

}  // namespace embedded_stereo
