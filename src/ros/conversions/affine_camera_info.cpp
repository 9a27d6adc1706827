#include "embedded_stereo/ros/affine_camera_info.h"

#include <cmath>
#include <cstdio>

#include "embedded_stereo/ros/stereo_geometry.h"

namespace embedded_stereo {

Status affineRectifiedCameraInfos(const sensor_msgs::CameraInfo& left_raw,
                                  const sensor_msgs::CameraInfo& right_raw,
                                  const AffineCorrection& correction,
                                  sensor_msgs::CameraInfo* left_rect,
                                  sensor_msgs::CameraInfo* right_rect, std::string* note) {
  if (note) note->clear();
  const cv::Size size(static_cast<int>(left_raw.width), static_cast<int>(left_raw.height));
  if (right_raw.width != left_raw.width || right_raw.height != left_raw.height)
    return Status::Error("left and right camera_info sizes differ (" + std::to_string(left_raw.width) + "x" +
                         std::to_string(left_raw.height) + " and " + std::to_string(right_raw.width) + "x" +
                         std::to_string(right_raw.height) + ")");
  Status status = checkCameraInfo(left_raw, size, "left");
  if (status) status = checkCameraInfo(right_raw, size, "right");
  if (status) status = checkAffineCorrection(correction, size);
  if (!status) return status;

  *left_rect = left_raw;
  left_rect->D.assign(left_raw.D.size(), 0.0);
  left_rect->R = {1, 0, 0, 0, 1, 0, 0, 0, 1};

  const double baseline = -right_raw.P[3] / right_raw.P[0];
  const cv::Matx23d forward = affineForwardMatrix(correction, size);
  const double cx_raw = right_raw.P[2], cy_raw = right_raw.P[6];
  const double cx = forward(0, 0) * cx_raw + forward(0, 1) * cy_raw + forward(0, 2);
  const double cy = forward(1, 0) * cx_raw + forward(1, 1) * cy_raw + forward(1, 2);
  const double fx = left_raw.P[0], fy = left_raw.P[5], cy_left = left_raw.P[6];
  if (note && std::abs(cy - cy_left) > 1.0) {
    char text[256];
    std::snprintf(text, sizeof text,
                  "the right camera_info's principal point row %.1f becomes %.1f after the affine "
                  "correction, but the left one is %.1f: the calibration did not describe the rows' "
                  "misalignment; the rectified right camera_info takes the left row",
                  cy_raw, cy, cy_left);
    *note = text;
  }
  *right_rect = right_raw;
  right_rect->D.assign(right_raw.D.size(), 0.0);
  right_rect->P = {fx, 0, cx, -fx * baseline, 0, fy, cy_left, 0, 0, 0, 1, 0};
  // R_z(roll) * R_raw: the rectified right camera is the raw one turned about its optical axis.
  // (A camera_info without R, all zeros as an uncalibrated camera_info_manager gives it: R = I.)
  boost::array<double, 9> raw_r = right_raw.R;
  bool all_zero = true;
  for (double v : raw_r) all_zero = all_zero && v == 0.0;
  if (all_zero) raw_r = {1, 0, 0, 0, 1, 0, 0, 0, 1};
  const double a = correction.roll_degrees * M_PI / 180.0;
  const double rz[9] = {std::cos(a), -std::sin(a), 0, std::sin(a), std::cos(a), 0, 0, 0, 1};
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) {
      double sum = 0;
      for (int k = 0; k < 3; ++k) sum += rz[r * 3 + k] * raw_r[k * 3 + c];
      right_rect->R[r * 3 + c] = sum;
    }
  return Status::Ok();
}

}  // namespace embedded_stereo
