// Scenes for the affine self-calibration tests: real rectified pairs with ground truth (Aloe
// from opencv-doc; cones and teddy from ../shared/data when present) whose right view is
// misaligned on purpose by a known correction's inverse, or by a perspective warp.
#pragma once

#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include <opencv2/imgproc.hpp>

#include "embedded_stereo/core/rectification/affine_correction.h"
#include "../../support/test_data.h"

namespace embedded_stereo {
namespace affine_test {

// Aloe (if opencv-doc is installed) and cones, teddy (if ../shared/data is there); prints
// what is skipped.
inline std::vector<testing_support::GroundTruthScene> rectifiedScenes() {
  std::vector<testing_support::GroundTruthScene> scenes;
  testing_support::GroundTruthScene scene;
  if (testing_support::loadAloeScene(&scene)) {
    scenes.push_back(scene);
  } else {
    std::printf("opencv-doc's Aloe pair is absent: Aloe skipped\n");
  }
  for (const char* name : {"cones", "teddy"}) {
    testing_support::GroundTruthScene m;
    if (testing_support::loadMiddleburyScene(name, &m)) {
      scenes.push_back(m);
    } else {
      std::printf("../shared/data/middlebury/%s is absent: skipped\n", name);
    }
  }
  return scenes;
}

// The raw right view that `correction` turns back into `right`: raw(q) = right(F q), F the
// correction's forward matrix (OpenCV's bicubic interpolation, black outside), so applying the
// correction to raw samples raw at F^-1 p and gives right(p).
inline cv::Mat misalignedRight(const cv::Mat& right, const AffineCorrection& correction) {
  cv::Mat raw;
  cv::warpAffine(right, raw, cv::Mat(affineForwardMatrix(correction, right.size())), right.size(),
                 cv::INTER_CUBIC | cv::WARP_INVERSE_MAP, cv::BORDER_CONSTANT, cv::Scalar::all(0));
  return raw;
}

// The right view as seen by a camera turned by `yaw_degrees` about its vertical axis and
// `pitch_degrees` about its horizontal axis (the homography K R K^-1, focal length = the image
// width, principal point at the centre): no affine correction makes its rows agree.
inline cv::Mat rotatedCameraRight(const cv::Mat& right, double yaw_degrees, double pitch_degrees) {
  const double f = right.cols, cx = (right.cols - 1) * 0.5, cy = (right.rows - 1) * 0.5;
  const cv::Matx33d k(f, 0, cx, 0, f, cy, 0, 0, 1);
  const double yaw = yaw_degrees * M_PI / 180.0, pitch = pitch_degrees * M_PI / 180.0;
  const cv::Matx33d ry(std::cos(yaw), 0, std::sin(yaw), 0, 1, 0, -std::sin(yaw), 0, std::cos(yaw));
  const cv::Matx33d rx(1, 0, 0, 0, std::cos(pitch), -std::sin(pitch), 0, std::sin(pitch), std::cos(pitch));
  const cv::Matx33d h = k * ry * rx * k.inv();
  cv::Mat raw;
  cv::warpPerspective(right, raw, cv::Mat(h), right.size(), cv::INTER_CUBIC, cv::BORDER_CONSTANT,
                      cv::Scalar::all(0));
  return raw;
}

}  // namespace affine_test
}  // namespace embedded_stereo
