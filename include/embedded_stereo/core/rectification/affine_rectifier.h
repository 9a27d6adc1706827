// Applies an AffineCorrection to right images the way an FPGA would: a precomputed map of
// fixed-point source coordinates per output pixel (kAffineFractionBits fraction bits) and
// integer bilinear interpolation with rounding. Pixels whose source falls outside the raw
// image are 0. No allocation per frame once configured for a size and the output has it.
//
// The arithmetic, exactly (what a test or an FPGA reproduces): for output pixel (x, y) the
// source (sx, sy) = affineInverseMatrix() * (x, y, 1) in doubles, X = llround(sx * 256),
// Y = llround(sy * 256). Outside unless 0 <= X <= (w - 1) * 256 and 0 <= Y <= (h - 1) * 256.
// x0 = X >> 8, fx = X & 255 (y0, fy likewise); p(i, j) the raw pixel at (x0 + i, y0 + j),
// where a neighbour beyond the last column / row (weight 0 there) reads the edge pixel;
// out = ((256 - fx)(256 - fy) p00 + fx (256 - fy) p10 + (256 - fx) fy p01 + fx fy p11 + 2^15) >> 16
// per channel, in unsigned 32-bit arithmetic (exact for 16-bit pixels too). So the identity
// gives the input back exactly, and an integer shift moves pixels exactly.
#pragma once

#include <cstdint>
#include <vector>

#include <opencv2/core.hpp>

#include "embedded_stereo/core/rectification/affine_correction.h"
#include "embedded_stereo/core/status.h"

namespace embedded_stereo {

constexpr int kAffineFractionBits = 8;  // 1/256 pixel

class AffineRectifier {
 public:
  // Precomputes the maps for images of `size` (checkAffineCorrection first).
  Status configure(const AffineCorrection& correction, const cv::Size& size);
  bool configured() const { return !size_.empty(); }
  const AffineCorrection& correction() const { return correction_; }
  const cv::Size& size() const { return size_; }

  // Transforms `raw` (CV_8UC1, CV_8UC3, CV_8UC4 or CV_16UC1, of the configured size; any
  // step) into `rectified` (same type and size; reallocated only if it differs). `rectified`
  // must not share memory with `raw`. Threads through cv::parallel_for_.
  Status apply(const cv::Mat& raw, cv::Mat* rectified) const;

 private:
  AffineCorrection correction_;
  cv::Size size_;
  // Per output pixel, row-major: source position in fixed point (X, Y) as above, or
  // INT32_MIN in map_x_ when the source is outside the raw image.
  std::vector<int32_t> map_x_, map_y_;
};

}  // namespace embedded_stereo
