// Applies an AffineCorrection to right images the way an FPGA would: a precomputed map of
// fixed-point source coordinates per output pixel (kAffineFractionBits fraction bits) and
// integer bilinear interpolation with rounding. Pixels whose source falls outside the raw
// image are 0. No allocation per frame once configured for a size and the output has it.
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
  // Per output pixel: source position in fixed point (x, y) << kAffineFractionBits, or
  // INT32_MIN in x when the 2x2 neighbourhood is not inside the raw image.
  std::vector<int32_t> map_x_, map_y_;
};

}  // namespace embedded_stereo
