#include "embedded_stereo/ros/stereo_geometry.h"

#include <cmath>
#include <sstream>

namespace embedded_stereo {
namespace {

std::string sizeText(int width, int height) {
  return std::to_string(width) + "x" + std::to_string(height);
}

bool allZero(const sensor_msgs::CameraInfo::_P_type& p) {
  for (double v : p) {
    if (v != 0.0) return false;
  }
  return true;
}

}  // namespace

Status checkCameraInfo(const sensor_msgs::CameraInfo& info, const cv::Size& image_size,
                       const std::string& side) {
  const std::string what = side + " camera_info";
  if (info.width == 0 || info.height == 0) {
    return Status::Error(what + " has no image size (width/height 0): missing calibration?");
  }
  if (static_cast<int>(info.width) != image_size.width ||
      static_cast<int>(info.height) != image_size.height) {
    return Status::Error(what + " is for " + sizeText(info.width, info.height) +
                         " images but the " + side + " image is " +
                         sizeText(image_size.width, image_size.height));
  }
  if (info.binning_x > 1 || info.binning_y > 1 || info.roi.width != 0 || info.roi.height != 0) {
    return Status::Error(what + " uses binning or a region of interest, which is not supported");
  }
  if (allZero(info.P)) {
    return Status::Error(what + " has an all-zero projection matrix P: camera not calibrated");
  }
  if (!(info.P[0] > 0.0) || !(info.P[5] > 0.0) || !std::isfinite(info.P[0]) ||
      !std::isfinite(info.P[5])) {
    std::ostringstream s;
    s << what << " has invalid focal lengths P[0] = " << info.P[0] << ", P[5] = " << info.P[5]
      << " (must be positive)";
    return Status::Error(s.str());
  }
  return Status::Ok();
}

Status stereoGeometryFromCameraInfo(const sensor_msgs::CameraInfo& left_info,
                                    const sensor_msgs::CameraInfo& right_info,
                                    const cv::Size& left_image_size,
                                    const cv::Size& right_image_size, StereoGeometry* geometry) {
  Status status = checkCameraInfo(left_info, left_image_size, "left");
  if (!status) return status;
  status = checkCameraInfo(right_info, right_image_size, "right");
  if (!status) return status;
  if (left_image_size != right_image_size) {
    return Status::Error("left image is " + sizeText(left_image_size.width, left_image_size.height) +
                         " but right image is " +
                         sizeText(right_image_size.width, right_image_size.height));
  }
  const double baseline = -right_info.P[3] / right_info.P[0];
  if (baseline == 0.0 || !std::isfinite(baseline)) {
    return Status::Error(
        "zero baseline: right camera_info P[3] (= -fx * baseline) is 0, depth is undefined");
  }
  if (baseline < 0.0) {
    std::ostringstream s;
    s << "negative baseline " << baseline << " (right camera_info P[3] = " << right_info.P[3]
      << " must be -fx * baseline < 0): left and right cameras swapped?";
    return Status::Error(s.str());
  }
  geometry->fx = left_info.P[0];
  geometry->fy = left_info.P[5];
  geometry->cx_left = left_info.P[2];
  geometry->cy_left = left_info.P[6];
  geometry->cx_right = right_info.P[2];
  geometry->baseline = baseline;
  geometry->size = left_image_size;
  return Status::Ok();
}

}  // namespace embedded_stereo
