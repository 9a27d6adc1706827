// Subpixel refinement of an integer SAD minimum, in integer fixed point (an FPGA can match it).
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>

#include "embedded_stereo/core/disparity.h"
#include "embedded_stereo/core/matcher_options.h"

namespace embedded_stereo {

// Fixed-point disparity (units of 1/kSubpixelScale pixel) of integer minimum `d` with cost c0
// and neighbour costs c_minus (at d-1) and c_plus (at d+1). Either neighbour may be kMaxCost
// (outside the searched or truncated range): the result is then d * kSubpixelScale. The offset
// is rounded to nearest (ties away from zero) and lies in [-kSubpixelScale/2, kSubpixelScale/2].
//   equiangular: offset = (c_minus - c_plus) / (2 * max(c_minus - c0, c_plus - c0))
//   parabola:    offset = (c_minus - c_plus) / (2 * (c_minus - 2 c0 + c_plus))
// Inline: the matcher calls it once per pixel.
inline int16_t refineSubpixel(int d, Cost c_minus, Cost c0, Cost c_plus, Subpixel method) {
  const int base = d * kSubpixelScale;
  if (method == Subpixel::kOff || c_minus == kMaxCost || c_plus == kMaxCost) {
    return static_cast<int16_t>(base);
  }
  const int64_t cm = c_minus, cp = c_plus, c = c0;
  const int64_t den = method == Subpixel::kEquiangular ? 2 * std::max(cm - c, cp - c)
                                                       : 2 * (cm - 2 * c + cp);
  if (den <= 0) return static_cast<int16_t>(base);  // flat: no information
  const int64_t num = (cm - cp) * kSubpixelScale;
  // Round to nearest, ties away from zero. |num| and den are below 2^36, so the correctly
  // rounded double quotient is within 2^-16 of exact and never crosses a .5 boundary that the
  // exact quotient does not reach (|num/den - (k + 1/2)| >= 1/(2 den) > 2^-37 otherwise);
  // quotients beyond +-kSubpixelScale are clamped anyway. A double division pipelines,
  // an integer one would stall the matcher.
  double q = static_cast<double>(num) / static_cast<double>(den);
  q = std::clamp(q, -static_cast<double>(kSubpixelScale), static_cast<double>(kSubpixelScale));
  int offset = static_cast<int>(q + std::copysign(0.5, q));  // branch-free rounding
  offset = std::clamp(offset, -kSubpixelScale / 2, kSubpixelScale / 2);
  return static_cast<int16_t>(base + offset);
}

}  // namespace embedded_stereo
