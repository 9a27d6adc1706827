// camera_info validation: every bad calibration is an error naming the problem.
#include <gtest/gtest.h>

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

}  // namespace
}  // namespace embedded_stereo
