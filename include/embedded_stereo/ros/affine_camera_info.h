// The camera_infos of an affine-rectified pair (rectify mode `affine`): the left image is not
// transformed, the right one by an AffineCorrection. The rectified pair shares the left
// camera's projection (that is what rectified means: one K for both), so the right P is the
// left P with the right principal point moved where the correction takes the raw right one
// (so disparity offsets, hence depth, stay metric) and the baseline of the raw right P:
//   left:  P as given, D cleared (the images are taken as undistorted), R = I
//   right: P = [fxL 0 c'x -fxL*B; 0 fyL cyL 0; 0 0 1 0], D cleared, R = R_z(roll) * R_raw
// where c' = scale * R(roll) (c_raw - centre) + centre + (tx, ty) and B = -P_raw[3] / P_raw[0].
// A right principal row c'y more than 1 px from cyL means the raw calibration disagrees with
// the correction (its rows were not aligned as the calibration said): reported, and the
// rectified right P takes the left row (the correction aligns the rows).
#pragma once

#include <string>

#include <sensor_msgs/CameraInfo.h>

#include "embedded_stereo/core/rectification/affine_correction.h"
#include "embedded_stereo/core/status.h"

namespace embedded_stereo {

// `note` (if not null) receives a remark worth a warning (the row disagreement above), or "".
// Fails with the reason if either raw camera_info is unusable (checkCameraInfo) or sizes differ.
Status affineRectifiedCameraInfos(const sensor_msgs::CameraInfo& left_raw,
                                  const sensor_msgs::CameraInfo& right_raw,
                                  const AffineCorrection& correction,
                                  sensor_msgs::CameraInfo* left_rect,
                                  sensor_msgs::CameraInfo* right_rect, std::string* note = nullptr);

}  // namespace embedded_stereo
