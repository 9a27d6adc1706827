// The synthetic scene as ROS messages, for the rostest nodes that write or publish it.
#pragma once

#include <algorithm>
#include <cstring>
#include <string>

#include <sensor_msgs/CameraInfo.h>
#include <sensor_msgs/Image.h>

#include "../support/synthetic_scene.h"

namespace embedded_stereo {
namespace testing_support {

const char* const kSyntheticLeftFrame = "synthetic_left_optical";
const char* const kSyntheticRightFrame = "synthetic_right_optical";

// camera_info of one camera of a synthetic rig (plumb_bob, no distortion).
inline sensor_msgs::CameraInfo toCameraInfo(const PinholeCalibration& c, const char* frame_id) {
  sensor_msgs::CameraInfo info;
  info.header.frame_id = frame_id;
  info.width = c.width;
  info.height = c.height;
  info.distortion_model = "plumb_bob";
  info.D.assign(c.D.begin(), c.D.end());
  std::copy(c.K.begin(), c.K.end(), info.K.begin());
  std::copy(c.R.begin(), c.R.end(), info.R.begin());
  std::copy(c.P.begin(), c.P.end(), info.P.begin());
  return info;
}

// A sensor_msgs/Image holding a copy of `image` (continuous rows, step = cols * elemSize).
inline sensor_msgs::Image toImage(const cv::Mat& image, const std::string& encoding, const char* frame_id) {
  sensor_msgs::Image msg;
  msg.header.frame_id = frame_id;
  msg.width = image.cols;
  msg.height = image.rows;
  msg.encoding = encoding;
  msg.is_bigendian = 0;
  msg.step = static_cast<uint32_t>(image.cols * image.elemSize());
  msg.data.resize(static_cast<size_t>(msg.step) * image.rows);
  for (int r = 0; r < image.rows; ++r)
    std::memcpy(&msg.data[static_cast<size_t>(r) * msg.step], image.ptr(r), msg.step);
  return msg;
}

// One stereo frame's four messages (stamps are set by whoever writes or publishes them).
struct StereoMessages {
  sensor_msgs::Image left, right;
  sensor_msgs::CameraInfo left_info, right_info;
};

// The rendered pair of `rig` (rgb8) with the rig's calibration.
inline StereoMessages goodStereoMessages(const SyntheticRig& rig, const SyntheticStereoPair& pair) {
  StereoMessages m;
  m.left = toImage(pair.left, "rgb8", kSyntheticLeftFrame);
  m.right = toImage(pair.right, "rgb8", kSyntheticRightFrame);
  m.left_info = toCameraInfo(leftCalibration(rig), kSyntheticLeftFrame);
  m.right_info = toCameraInfo(rightCalibration(rig), kSyntheticRightFrame);
  return m;
}

}  // namespace testing_support
}  // namespace embedded_stereo
