// CameraInfo pairs of known geometry for the conversion tests.
#pragma once

#include <string>

#include <sensor_msgs/CameraInfo.h>

namespace embedded_stereo {
namespace test_fixtures {

// Rectified camera_info: P = [fx 0 cx Tx; 0 fy cy 0; 0 0 1 0], K likewise, no distortion.
inline sensor_msgs::CameraInfo rectifiedInfo(int width, int height, double fx, double fy,
                                             double cx, double cy, double Tx,
                                             const std::string& frame_id) {
  sensor_msgs::CameraInfo info;
  info.header.frame_id = frame_id;
  info.width = width;
  info.height = height;
  info.distortion_model = "plumb_bob";
  info.D.assign(5, 0.0);
  info.K = {fx, 0, cx, 0, fy, cy, 0, 0, 1};
  info.R = {1, 0, 0, 0, 1, 0, 0, 0, 1};
  info.P = {fx, 0, cx, Tx, 0, fy, cy, 0, 0, 0, 1, 0};
  return info;
}

// A parallel or verged pair: baseline in metres, right Tx = -fx * baseline.
struct StereoPairInfo {
  sensor_msgs::CameraInfo left, right;
};
inline StereoPairInfo stereoPair(int width, int height, double fx, double fy, double cx_left,
                                 double cx_right, double cy, double baseline) {
  return {rectifiedInfo(width, height, fx, fy, cx_left, cy, 0.0, "left_optical"),
          rectifiedInfo(width, height, fx, fy, cx_right, cy, -fx * baseline, "right_optical")};
}

}  // namespace test_fixtures
}  // namespace embedded_stereo
