// Affine rectification (thesis 4.5.1): for rigs whose misalignment is mostly a roll of one
// camera about its optical axis and a shift, only the right image is transformed, by a roll
// rotation, x/y translations and optionally a small scale, about a centre:
//   p_rectified = scale * R(roll) * (p_raw - centre) + centre + (tx, ty)
// (pixel coordinates, x right, y down; a positive roll turns the image content clockwise on
// screen, i.e. from +x towards +y). The parameters live in a small YAML file
// (config/affine_identity.yaml shows every key).
#pragma once

#include <string>

#include <opencv2/core.hpp>

#include "embedded_stereo/core/status.h"

namespace embedded_stereo {

struct AffineCorrection {
  double roll_degrees = 0.0;
  double tx = 0.0;      // pixels, added to rectified x (changes every disparity by -tx)
  double ty = 0.0;      // pixels, added to rectified y
  double scale = 1.0;   // 1 = none; a small focal-length difference of the right camera
  // Centre of rotation and scale, pixels; negative = the image centre ((w - 1) / 2, (h - 1) / 2).
  double centre_x = -1.0;
  double centre_y = -1.0;
};

// The centre the correction uses for an image of `size`.
cv::Point2d affineCentre(const AffineCorrection& correction, const cv::Size& size);

// The 2x3 matrix of the correction, raw right pixel -> rectified right pixel.
cv::Matx23d affineForwardMatrix(const AffineCorrection& correction, const cv::Size& size);
// Its inverse, rectified right pixel -> raw right pixel (what the maps sample).
cv::Matx23d affineInverseMatrix(const AffineCorrection& correction, const cv::Size& size);

// Refuses a correction that is not finite or not plausible for affine rectification: |roll|
// at most 15 degrees, |tx|, |ty| at most a quarter of the image width / height, scale within
// [0.8, 1.25], centre inside the image (when given). `size` may be empty (no size checks).
Status checkAffineCorrection(const AffineCorrection& correction, const cv::Size& size);

// Reads / writes the YAML file (keys roll_degrees, tx, ty, scale, centre_x, centre_y; missing
// keys keep their defaults, unknown keys are refused). write adds `comment` lines (# ...)
// on top, e.g. the estimate's report.
Status readAffineCorrection(const std::string& path, AffineCorrection* correction);
Status parseAffineCorrection(const std::string& yaml_text, AffineCorrection* correction);
Status writeAffineCorrection(const std::string& path, const AffineCorrection& correction,
                             const std::string& comment = "");

}  // namespace embedded_stereo
