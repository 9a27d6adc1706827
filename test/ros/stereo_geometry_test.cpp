// camera_info validation: every bad calibration is an error naming the problem.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include <opencv2/calib3d.hpp>
#include <opencv2/core/persistence.hpp>

#include "../support/test_data.h"
#include "camera_info_fixtures.h"
#include "embedded_stereo/ros/stereo_geometry.h"

namespace embedded_stereo {
namespace {

using test_fixtures::stereoPair;

const cv::Size kSize(64, 48);

Status geometryOf(const test_fixtures::StereoPairInfo& pair, StereoGeometry* geometry,
                  cv::Size left = kSize, cv::Size right = kSize) {
  return stereoGeometryFromCameraInfo(pair.left, pair.right, left, right, geometry);
}

void expectError(const Status& status, const std::string& words) {
  ASSERT_FALSE(status.ok()) << "expected an error about: " << words;
  EXPECT_NE(status.message().find(words), std::string::npos) << status.message();
}

TEST(StereoGeometry, ReadsFocalLengthBaselineAndPrincipalPointsFromP) {
  auto pair = stereoPair(64, 48, 500.0, 510.0, 30.0, 25.0, 20.0, 0.12);
  StereoGeometry geometry;
  ASSERT_TRUE(geometryOf(pair, &geometry).ok());
  EXPECT_DOUBLE_EQ(geometry.fx, 500.0);
  EXPECT_DOUBLE_EQ(geometry.fy, 510.0);
  EXPECT_DOUBLE_EQ(geometry.cx_left, 30.0);
  EXPECT_DOUBLE_EQ(geometry.cx_right, 25.0);
  EXPECT_DOUBLE_EQ(geometry.cy_left, 20.0);
  EXPECT_NEAR(geometry.baseline, 0.12, 1e-12);
  EXPECT_EQ(geometry.size, kSize);
}

TEST(StereoGeometry, UsesProjectionNotIntrinsics) {
  auto pair = stereoPair(64, 48, 500.0, 500.0, 30.0, 30.0, 20.0, 0.1);
  pair.left.K[0] = 123.0;  // unrectified intrinsics differ: P is what counts
  StereoGeometry geometry;
  ASSERT_TRUE(geometryOf(pair, &geometry).ok());
  EXPECT_DOUBLE_EQ(geometry.fx, 500.0);
}

TEST(StereoGeometry, DifferentFrameIdsAreNormal) {
  auto pair = stereoPair(64, 48, 500.0, 500.0, 30.0, 30.0, 20.0, 0.1);
  pair.left.header.frame_id = "cam0";
  pair.right.header.frame_id = "cam1";
  StereoGeometry geometry;
  EXPECT_TRUE(geometryOf(pair, &geometry).ok());
}

TEST(StereoGeometry, AllZeroProjectionIsRejected) {
  auto pair = stereoPair(64, 48, 500.0, 500.0, 30.0, 30.0, 20.0, 0.1);
  pair.right.P.fill(0.0);
  StereoGeometry geometry;
  expectError(geometryOf(pair, &geometry), "right camera_info has an all-zero projection");
}

TEST(StereoGeometry, MissingCalibrationIsRejected) {
  sensor_msgs::CameraInfo empty;
  auto pair = stereoPair(64, 48, 500.0, 500.0, 30.0, 30.0, 20.0, 0.1);
  StereoGeometry geometry;
  expectError(stereoGeometryFromCameraInfo(empty, pair.right, kSize, kSize, &geometry),
              "left camera_info has no image size");
}

TEST(StereoGeometry, ZeroBaselineIsRejected) {
  auto pair = stereoPair(64, 48, 500.0, 500.0, 30.0, 30.0, 20.0, 0.0);
  StereoGeometry geometry;
  expectError(geometryOf(pair, &geometry), "zero baseline");
}

TEST(StereoGeometry, NegativeBaselineIsRejected) {
  auto pair = stereoPair(64, 48, 500.0, 500.0, 30.0, 30.0, 20.0, -0.1);
  StereoGeometry geometry;
  expectError(geometryOf(pair, &geometry), "negative baseline");
}

TEST(StereoGeometry, SizeMismatchWithImageIsRejected) {
  auto pair = stereoPair(64, 48, 500.0, 500.0, 30.0, 30.0, 20.0, 0.1);
  StereoGeometry geometry;
  expectError(geometryOf(pair, &geometry, cv::Size(32, 48)),
              "left camera_info is for 64x48 images but the left image is 32x48");
  expectError(geometryOf(pair, &geometry, kSize, cv::Size(64, 24)),
              "right camera_info is for 64x48 images but the right image is 64x24");
}

TEST(StereoGeometry, LeftAndRightSizesMustAgree) {
  auto pair = stereoPair(64, 48, 500.0, 500.0, 30.0, 30.0, 20.0, 0.1);
  pair.right.width = 32;
  StereoGeometry geometry;
  expectError(geometryOf(pair, &geometry, kSize, cv::Size(32, 48)),
              "left image is 64x48 but right image is 32x48");
}

TEST(StereoGeometry, NonPositiveFocalLengthIsRejected) {
  auto pair = stereoPair(64, 48, 500.0, 500.0, 30.0, 30.0, 20.0, 0.1);
  pair.left.P[5] = 0.0;
  StereoGeometry geometry;
  expectError(geometryOf(pair, &geometry), "invalid focal lengths");
}

TEST(StereoGeometry, BinningIsRejectedNotMisread) {
  auto pair = stereoPair(64, 48, 500.0, 500.0, 30.0, 30.0, 20.0, 0.1);
  pair.left.binning_x = 2;
  StereoGeometry geometry;
  expectError(geometryOf(pair, &geometry), "binning");
}

// Issue 7, fault 4: non-finite calibration was published as data (points at the origin, 0 m
// depth, NaN clouds). Every P entry the stages use is checked, with the entry named.
TEST(StereoGeometry, NonFiniteProjectionEntriesAreRejectedByName) {
  const double inf = std::numeric_limits<double>::infinity();
  const double nan = std::numeric_limits<double>::quiet_NaN();
  StereoGeometry geometry;
  for (int index : {0, 2, 3, 5, 6, 7, 10}) {
    for (double bad : {inf, -inf, nan}) {
      for (bool right : {false, true}) {
        auto pair = stereoPair(64, 48, 500.0, 500.0, 30.0, 30.0, 20.0, 0.1);
        (right ? pair.right : pair.left).P[index] = bad;
        const Status status = geometryOf(pair, &geometry);
        SCOPED_TRACE((right ? "right P[" : "left P[") + std::to_string(index) + "] = " + std::to_string(bad));
        expectError(status, std::string(right ? "right" : "left") + " camera_info has P[" +
                                std::to_string(index) + "] = ");
        EXPECT_NE(status.message().find("must be finite"), std::string::npos) << status.message();
        EXPECT_EQ(status.message().find("zero baseline"), std::string::npos) << status.message();
      }
    }
  }
}

TEST(StereoGeometry, ImplausibleProjectionsAreRejected) {
  StereoGeometry geometry;
  auto pair = stereoPair(64, 48, 1e9, 1e9, 30.0, 30.0, 20.0, 0.1);
  expectError(geometryOf(pair, &geometry), "implausible focal lengths");
  pair = stereoPair(64, 48, 500.0, 50.0, 30.0, 30.0, 20.0, 0.1);
  expectError(geometryOf(pair, &geometry), "aspect beyond 1:5");
  pair = stereoPair(64, 48, 500.0, 500.0, 30.0, 1e6, 20.0, 0.1);
  expectError(geometryOf(pair, &geometry), "right camera_info has an implausible principal point");
  pair = stereoPair(64, 48, 500.0, 500.0, 30.0, 30.0, 20.0, 0.1);
  pair.left.P[10] = 2.0;
  expectError(geometryOf(pair, &geometry), "left camera_info has a last row P[8..10] = 0 0 2");
  pair = stereoPair(64, 48, 500.0, 500.0, 30.0, 30.0, 20.0, 0.1);
  pair.right.P[1] = 100.0;
  expectError(geometryOf(pair, &geometry), "skew");
  pair = stereoPair(64, 48, 500.0, 500.0, 30.0, 30.0, 20.0, 1e9);
  expectError(geometryOf(pair, &geometry), "implausible baseline");
}

TEST(StereoGeometry, ProjectionsOfDifferentCamerasAreNotAPair) {
  StereoGeometry geometry;
  auto pair = stereoPair(64, 48, 500.0, 500.0, 30.0, 30.0, 20.0, 0.1);
  pair.right.P[0] = 520.0;
  expectError(geometryOf(pair, &geometry), "left and right focal lengths differ");
  pair = stereoPair(64, 48, 500.0, 500.0, 30.0, 30.0, 20.0, 0.1);
  pair.right.P[6] = 24.0;
  expectError(geometryOf(pair, &geometry), "rows of the pair do not correspond");
  pair = stereoPair(64, 48, 500.0, 500.0, 30.0, 30.0, 20.0, 0.0);
  pair.right.P[7] = -50.0;
  expectError(geometryOf(pair, &geometry), "vertical stereo");
  pair = stereoPair(64, 48, 500.0, 500.0, 30.0, 30.0, 20.0, 0.1);
  pair.right.P[7] = -20.0;
  expectError(geometryOf(pair, &geometry), "not rectified horizontally");
}

// Rectification (rectify nodelet, mode calibrated) also uses K, D and R.
TEST(RectificationCalibration, NonFiniteOrImplausibleIntrinsicsAreRejected) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  auto good = stereoPair(64, 48, 50.0, 50.0, 31.5, 31.5, 23.5, 0.1).left;
  EXPECT_TRUE(checkRectificationCalibration(good, kSize, "left").ok());
  auto info = good;
  info.D[0] = nan;
  expectError(checkRectificationCalibration(info, kSize, "left"), "left camera_info has D[0] = nan");
  info = good;
  info.K[4] = std::numeric_limits<double>::infinity();
  expectError(checkRectificationCalibration(info, kSize, "left"), "K[4] = inf");
  info = good;
  info.R[3] = nan;
  expectError(checkRectificationCalibration(info, kSize, "left"), "R[3] = nan");
  info = good;
  info.K.fill(0.0);
  expectError(checkRectificationCalibration(info, kSize, "left"), "all-zero camera matrix K");
  info = good;
  info.R = {1, 0, 0, 0, 2, 0, 0, 0, 1};
  expectError(checkRectificationCalibration(info, kSize, "left"), "not a rotation");
  info = good;
  info.R = {1, 0, 0, 0, 1, 0, 0, 0, -1};
  expectError(checkRectificationCalibration(info, kSize, "left"), "not a rotation");
}

TEST(RectificationCalibration, HugeDistortionIsRejected) {
  const auto good = stereoPair(64, 48, 50.0, 50.0, 31.5, 31.5, 23.5, 0.1).left;
  for (const std::vector<double>& d : std::vector<std::vector<double>>{
           {1e6, 0, 0, 0, 0}, {-50, 0, 0, 0, 0}, {0, 0, 0, 0, 1e9}, {0, 0, 5, 0, 0}}) {
    auto info = good;
    info.D = d;
    const Status status = checkRectificationCalibration(info, kSize, "right");
    expectError(status, "maps the rectified image implausibly");
    EXPECT_NE(status.message().find("check the distortion coefficients D = ["), std::string::npos)
        << status.message();
  }
  auto info = good;
  info.D.assign(3, 0.1);  // no OpenCV model has 3 coefficients
  expectError(checkRectificationCalibration(info, kSize, "left"), "cannot be applied");
}

// Real calibrations pass: the rig whose chessboard pairs Debian's opencv-doc ships
// (left_intrinsics.yml: strong barrel distortion, k1 = -0.27; intrinsics.yml: both cameras),
// rectified as stereoRectify does with alpha 0 (only valid pixels) and 1 (all raw pixels).
TEST(RectificationCalibration, RealCalibrationsOfTheOpenCvRigPass) {
  const std::string dir = testing_support::opencvDocDataDir();
  if (dir.empty()) GTEST_SKIP() << "opencv-doc example data not installed";
  const cv::Size size(640, 480);
  auto toInfo = [&](const cv::Mat& K, const cv::Mat& D, const cv::Mat& R, const cv::Mat& P) {
    sensor_msgs::CameraInfo info;
    info.width = size.width;
    info.height = size.height;
    info.distortion_model = "plumb_bob";
    info.D.assign(D.begin<double>(), D.end<double>());
    for (int i = 0; i < 9; ++i) info.K[i] = K.at<double>(i / 3, i % 3);
    for (int i = 0; i < 9; ++i) info.R[i] = R.at<double>(i / 3, i % 3);
    for (int i = 0; i < 12; ++i) info.P[i] = P.at<double>(i / 4, i % 4);
    return info;
  };
  cv::FileStorage single(dir + "/left_intrinsics.yml", cv::FileStorage::READ);
  ASSERT_TRUE(single.isOpened());
  cv::Mat K, D;
  single["camera_matrix"] >> K;
  single["distortion_coefficients"] >> D;
  for (double alpha : {0.0, 1.0}) {
    cv::Mat P = cv::Mat::zeros(3, 4, CV_64F);
    cv::getOptimalNewCameraMatrix(K, D, size, alpha).copyTo(P(cv::Rect(0, 0, 3, 3)));
    const Status status = checkRectificationCalibration(toInfo(K, D, cv::Mat::eye(3, 3, CV_64F), P), size, "left");
    EXPECT_TRUE(status.ok()) << "alpha " << alpha << ": " << status.message();
  }
  cv::FileStorage pair(dir + "/intrinsics.yml", cv::FileStorage::READ);
  ASSERT_TRUE(pair.isOpened());
  cv::Mat M1, D1, M2, D2;
  pair["M1"] >> M1;
  pair["D1"] >> D1;
  pair["M2"] >> M2;
  pair["D2"] >> D2;
  // Extrinsics of a side-by-side rig: 6 cm baseline, about a degree of misalignment.
  const cv::Mat rotation_vector = (cv::Mat_<double>(3, 1) << 0.01, -0.015, 0.005);
  cv::Mat R;
  cv::Rodrigues(rotation_vector, R);
  const cv::Mat T = (cv::Mat_<double>(3, 1) << -0.06, 0.001, 0.0005);
  for (double alpha : {0.0, 1.0}) {
    cv::Mat R1, R2, P1, P2, Q;
    cv::stereoRectify(M1, D1, M2, D2, size, R, T, R1, R2, P1, P2, Q, cv::CALIB_ZERO_DISPARITY, alpha);
    const sensor_msgs::CameraInfo left = toInfo(M1, D1, R1, P1), right = toInfo(M2, D2, R2, P2);
    Status status = checkRectificationCalibration(left, size, "left");
    EXPECT_TRUE(status.ok()) << "alpha " << alpha << ": " << status.message();
    status = checkRectificationCalibration(right, size, "right");
    EXPECT_TRUE(status.ok()) << "alpha " << alpha << ": " << status.message();
    StereoGeometry geometry;
    status = stereoGeometryFromCameraInfo(left, right, size, size, &geometry);
    ASSERT_TRUE(status.ok()) << status.message();
    EXPECT_NEAR(geometry.baseline, 0.06, 0.001);
  }
}

}  // namespace
}  // namespace embedded_stereo
