// Frames of the hardening rostest (issue 7): the good frame of the synthetic scene, the faults
// (oversized frames, camera_infos with non-finite or implausible values, skewed stamps) and
// the messages a frame is published as.
#pragma once

#include <functional>
#include <limits>
#include <string>
#include <vector>

#include <sensor_msgs/CameraInfo.h>
#include <sensor_msgs/Image.h>

#include "../support/synthetic_scene.h"
#include "synthetic_messages.h"

namespace embedded_stereo {
namespace testing_support {

const char* const kHardeningLeftFrame = kSyntheticLeftFrame;
const char* const kHardeningRightFrame = kSyntheticRightFrame;

// One stereo frame as published (stamps set at publication), or only its left half.
struct StereoFrameMessages : StereoMessages {
  bool left_only = false;
  double right_stamp_offset = 0.0;  // seconds added to the right image's and info's stamp
};

// The rendered scene of `rig` as a good frame (rgb8, the rig's calibration).
inline StereoFrameMessages goodFrame(const SyntheticRig& rig, const SyntheticStereoPair& pair) {
  StereoFrameMessages m;
  static_cast<StereoMessages&>(m) = goodStereoMessages(rig, pair);
  return m;
}

// A width x height mono8 pair of noise with a consistent calibration (fault 2's 8000x8000).
inline StereoFrameMessages noiseFrame(int width, int height) {
  cv::Mat left(height, width, CV_8UC1), right;
  cv::randu(left, 0, 256);
  right = left.clone();
  SyntheticRig rig;
  rig.width = width;
  rig.height = height;
  rig.cx_left = rig.cx_right = (width - 1) / 2.0;
  rig.cy = (height - 1) / 2.0;
  StereoFrameMessages m;
  m.left = toImage(left, "mono8", kHardeningLeftFrame);
  m.right = toImage(right, "mono8", kHardeningRightFrame);
  m.left_info = toCameraInfo(leftCalibration(rig), kHardeningLeftFrame);
  m.right_info = toCameraInfo(rightCalibration(rig), kHardeningRightFrame);
  return m;
}

// A fault made of camera_info values: which camera, what is changed, where it is used.
struct CalibrationFault {
  std::string name;
  std::function<void(sensor_msgs::CameraInfo* left, sensor_msgs::CameraInfo* right)> apply;
  bool used_without_rectification;  // P is used by every stage, K, D, R only by rectify
  std::string expected;             // in the refusal
  std::string forbidden;            // must not be in the refusal
};

inline std::vector<CalibrationFault> calibrationFaults() {
  const double inf = std::numeric_limits<double>::infinity();
  const double nan = std::numeric_limits<double>::quiet_NaN();
  return {
      {"right_P2_inf", [=](auto*, auto* r) { r->P[2] = inf; }, true, "right camera_info has P[2] = inf", ""},
      {"right_P2_nan", [=](auto*, auto* r) { r->P[2] = nan; }, true, "right camera_info has P[2] = nan", ""},
      {"left_P6_nan", [=](auto* l, auto*) { l->P[6] = nan; }, true, "left camera_info has P[6] = nan", ""},
      {"right_P3_nan", [=](auto*, auto* r) { r->P[3] = nan; }, true, "right camera_info has P[3] = nan",
       "zero baseline"},
      {"left_D0_nan", [=](auto* l, auto*) { l->D[0] = nan; }, false, "left camera_info has D[0] = nan", ""},
      {"right_D_huge", [=](auto*, auto* r) { r->D = {1e6, 0, 0, 0, 0}; }, false,
       "check the distortion coefficients D = [1e+06", ""},
  };
}

}  // namespace testing_support
}  // namespace embedded_stereo
