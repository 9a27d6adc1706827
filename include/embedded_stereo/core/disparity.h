// The disparity conventions of embedded_stereo, defined once here and used everywhere:
// sign, fixed-point scale, invalid values and the principal-point offset.
#pragma once

#include <cmath>
#include <cstdint>
#include <limits>

namespace embedded_stereo {

// Disparity d of a left-image pixel at column x_l matched to right-image column x_r:
//   d = x_l - x_r   (pixels; positive for points in front of a parallel rig).
// The matcher searches d in [min_disparity, min_disparity + disparity_range - 1].
//
// Integer disparities (evidence planes) are int16 pixels; kInvalidDisparity16 marks a pixel
// that has no candidate (its window leaves the image, or no disparity fits) or was rejected.
constexpr int16_t kInvalidDisparity16 = std::numeric_limits<int16_t>::min();

// Fixed-point disparities (the matcher's refined output, also what an FPGA produces) carry
// kSubpixelBits fractional bits: value = disparity * kSubpixelScale. Invalid is
// kInvalidDisparity16 as well.
constexpr int kSubpixelBits = 4;
constexpr int kSubpixelScale = 1 << kSubpixelBits;

// Float disparities (DisparityImage, .pfm) are pixels; invalid pixels are NaN.
constexpr float kInvalidDisparity = std::numeric_limits<float>::quiet_NaN();
inline bool isValidDisparity(float d) { return std::isfinite(d); }

// Matching cost (SAD over the window, grey levels). kMaxCost means "no candidate".
using Cost = int32_t;
constexpr Cost kMaxCost = std::numeric_limits<Cost>::max();

// Principal-point offset. For a verged rig (cx_l != cx_r after rectification) the pixel
// disparity x_l - x_r differs from the geometric disparity that gives depth by
//   d_geometric = (x_l - x_r) - (cx_l - cx_r).
// The published DisparityImage carries d_geometric (as stereo_msgs requires), so
//   Z = f * T / d_geometric.
// This offset is applied in exactly one place: toGeometricDisparity(), called by the
// conversion to DisparityImage. The matcher, the evidence and the confidence filter work in
// pixel disparities.
inline float toGeometricDisparity(float pixel_disparity, double cx_left, double cx_right) {
  return pixel_disparity - static_cast<float>(cx_left - cx_right);
}

// Depth in metres of a geometric disparity, given focal length f (pixels) and baseline T
// (metres). Returns NaN for invalid or non-positive disparities.
inline float depthFromDisparity(float geometric_disparity, double f, double T) {
  if (!(geometric_disparity > 0.0f)) return std::numeric_limits<float>::quiet_NaN();
  return static_cast<float>(f * T / geometric_disparity);
}

}  // namespace embedded_stereo
