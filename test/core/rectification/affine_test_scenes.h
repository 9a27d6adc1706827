// Scenes for the affine self-calibration tests: real rectified pairs with ground truth (Aloe
// from opencv-doc; cones and teddy from ../shared/data when present) whose right view is
// misaligned on purpose by a known correction's inverse, or by a perspective warp; and, for
// the insufficiency check, more rectified pairs without ground truth (the other Middlebury and
// the outdoor scenes of ../shared/data, synthetic textures, low-texture variants).
#pragma once

#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include <opencv2/imgcodecs.hpp>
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

// A rectified stereo pair without ground truth.
struct RectifiedPair {
  std::string name;
  cv::Mat left, right;
};

// Gaussian-blurred uniform noise in [0, 1] (CV_32F), seeded.
inline cv::Mat blurredNoise(const cv::Size& size, unsigned seed, double sigma) {
  cv::Mat noise(size, CV_32F);
  cv::RNG(seed).fill(noise, cv::RNG::UNIFORM, 0.0, 1.0);
  cv::GaussianBlur(noise, noise, cv::Size(), sigma);
  cv::normalize(noise, noise, 0, 1, cv::NORM_MINMAX);
  return noise;
}

// A synthetic rectified pair of a slanted plane: left = `texture` (CV_32F in [0, 1]), right
// sampled where the disparity d = d0 + d1 x / width puts it (bicubic), rows untouched.
inline RectifiedPair planePair(const std::string& name, const cv::Mat& texture, double d0, double d1) {
  RectifiedPair pair{name, {}, {}};
  texture.convertTo(pair.left, CV_8U, 255.0);
  cv::Mat map_x(texture.size(), CV_32F), map_y(texture.size(), CV_32F);
  for (int y = 0; y < texture.rows; ++y) {
    for (int x = 0; x < texture.cols; ++x) {
      map_x.at<float>(y, x) = static_cast<float>(x + d0 + d1 * x / texture.cols);
      map_y.at<float>(y, x) = static_cast<float>(y);
    }
  }
  cv::remap(pair.left, pair.right, map_x, map_y, cv::INTER_CUBIC, cv::BORDER_REFLECT);
  return pair;
}

// Texture all over (two scales of blurred noise), 480 x 360.
inline RectifiedPair syntheticTexturePair() {
  const cv::Size size(480, 360);
  const cv::Mat texture = 0.6 * blurredNoise(size, 1, 1.5) + 0.4 * blurredNoise(size, 2, 6.0);
  return planePair("synthetic texture", texture, 8.0, 12.0);
}

// Low texture, 480 x 360: a gentle grey ramp with three textured patches, all in the left
// half of the image (the matches cover 19 of the 64 cells of an 8 x 8 grid).
inline RectifiedPair syntheticLowTexturePair() {
  const cv::Size size(480, 360);
  cv::Mat image(size, CV_32F);
  for (int y = 0; y < size.height; ++y) {
    for (int x = 0; x < size.width; ++x) {
      image.at<float>(y, x) = 0.3f + 0.2f * x / size.width + 0.1f * y / size.height;
    }
  }
  const cv::Mat detail = blurredNoise(size, 3, 1.2);
  for (const cv::Rect& r : {cv::Rect(40, 40, 90, 70), cv::Rect(60, 200, 70, 90), cv::Rect(170, 130, 60, 60)}) {
    image(r) = image(r) * 0.3 + detail(r) * 0.7;
  }
  return planePair("synthetic low texture", image, 10.0, 6.0);
}

// A Middlebury-style scene with large textureless areas: both views of `scene` with their
// right two thirds blurred flat (Gaussian, sigma 25 px), so the matches lie in the left third.
inline RectifiedPair flattenedPair(const testing_support::GroundTruthScene& scene) {
  RectifiedPair pair{scene.name + " flattened", scene.left.clone(), scene.right.clone()};
  const cv::Rect flat(scene.left.cols / 3, 0, scene.left.cols - scene.left.cols / 3, scene.left.rows);
  for (cv::Mat* view : {&pair.left, &pair.right}) {
    cv::Mat part = (*view)(flat);
    cv::GaussianBlur(part, part, cv::Size(), 25);
  }
  return pair;
}

// An outdoor scene of ../shared/data/outdoor by folder name; false if absent.
inline bool loadOutdoorPair(const std::string& folder, RectifiedPair* pair) {
  const std::string root = testing_support::sharedDataDir();
  if (root.empty()) return false;
  const std::string dir = root + "/outdoor/" + folder;
  pair->name = folder;
  pair->left = cv::imread(dir + "/left.png", cv::IMREAD_COLOR);
  pair->right = cv::imread(dir + "/right.png", cv::IMREAD_COLOR);
  return !pair->left.empty() && !pair->right.empty();
}

// Both views at half size (INTER_AREA).
inline RectifiedPair halfSize(const std::string& name, const cv::Mat& left, const cv::Mat& right) {
  RectifiedPair pair{name, {}, {}};
  cv::resize(left, pair.left, cv::Size(), 0.5, 0.5, cv::INTER_AREA);
  cv::resize(right, pair.right, cv::Size(), 0.5, 0.5, cv::INTER_AREA);
  return pair;
}

}  // namespace affine_test
}  // namespace embedded_stereo
