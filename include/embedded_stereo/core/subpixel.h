// Subpixel refinement of an integer SAD minimum, in integer fixed point (an FPGA can match it).
#pragma once

#include <algorithm>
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
  // Round to nearest, ties away from zero.
  int64_t offset = num >= 0 ? (num + den / 2) / den : -((-num + den / 2) / den);
  offset = std::clamp<int64_t>(offset, -kSubpixelScale / 2, kSubpixelScale / 2);
  return static_cast<int16_t>(base + offset);
}

}  // namespace embedded_stereo
