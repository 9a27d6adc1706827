// The camera_infos of rectify mode affine (affineRectifiedCameraInfos): depth stays metric.
// A rig whose right camera is misaligned by roll and shifts: a point seen in the raw right
// image lands, after the correction, where the rectified right camera_info projects it, and
// that camera_info has the left one's focal length and row and the raw baseline.
#include <cmath>

#include <gtest/gtest.h>

#include "camera_info_fixtures.h"
#include "embedded_stereo/ros/affine_camera_info.h"
#include "embedded_stereo/ros/stereo_geometry.h"

namespace embedded_stereo {
namespace {

cv::Point2d apply(const cv::Matx23d& m, const cv::Point2d& p) {
  return {m(0, 0) * p.x + m(0, 1) * p.y + m(0, 2), m(1, 0) * p.x + m(1, 1) * p.y + m(1, 2)};
}

TEST(AffineCameraInfo, TheRectifiedRightCameraProjectsWhereTheCorrectionTakesRawPixels) {
  const cv::Size size(640, 480);
  const double f = 520.0, baseline = 0.12;
  // The true (aligned) rig and the correction that maps the raw right image onto it.
  const auto truth = test_fixtures::stereoPair(size.width, size.height, f, f, 319.5, 311.0, 239.5, baseline);
  AffineCorrection correction;
  correction.roll_degrees = 1.7;
  correction.tx = -4.0;
  correction.ty = 3.5;
  correction.scale = 1.004;
  const cv::Matx23d forward = affineForwardMatrix(correction, size);
  const cv::Matx23d inverse = affineInverseMatrix(correction, size);
  // The raw right camera_info: the true principal point moved by the misalignment (what a
  // calibration of the misaligned camera would say), focal length off by the scale.
  sensor_msgs::CameraInfo raw_right = truth.right;
  const cv::Point2d raw_c = apply(inverse, {truth.right.P[2], truth.right.P[6]});
  raw_right.P[2] = raw_right.K[2] = raw_c.x;
  raw_right.P[6] = raw_right.K[5] = raw_c.y;
  raw_right.P[0] = raw_right.K[0] = f / correction.scale;
  raw_right.P[5] = raw_right.K[4] = f / correction.scale;
  raw_right.P[3] = -raw_right.P[0] * baseline;

  sensor_msgs::CameraInfo left_rect, right_rect;
  std::string note;
  ASSERT_TRUE(affineRectifiedCameraInfos(truth.left, raw_right, correction, &left_rect, &right_rect, &note).ok());
  EXPECT_EQ(note, "");
  EXPECT_NEAR(right_rect.P[0], f, 1e-9);
  EXPECT_NEAR(right_rect.P[2], truth.right.P[2], 1e-9);
  EXPECT_NEAR(right_rect.P[6], truth.left.P[6], 1e-9);
  EXPECT_NEAR(-right_rect.P[3] / right_rect.P[0], baseline, 1e-12);
  for (double d : left_rect.D) EXPECT_EQ(d, 0.0);
  // Points at several depths: true right pixel = corrected raw pixel = rect P projection.
  for (double z : {0.8, 2.0, 7.5}) {
    for (double x : {-0.5, 0.0, 0.7}) {
      for (double y : {-0.3, 0.2}) {
        const cv::Point2d true_right(f * (x - baseline) / z + truth.right.P[2], f * y / z + truth.right.P[6]);
        const cv::Point2d raw = apply(inverse, true_right);
        const cv::Point2d corrected = apply(forward, raw);
        const cv::Point2d projected((right_rect.P[0] * x + right_rect.P[2] * z + right_rect.P[3]) / z,
                                    (right_rect.P[5] * y + right_rect.P[6] * z) / z);
        EXPECT_NEAR(corrected.x, projected.x, 1e-9);
        EXPECT_NEAR(corrected.y, projected.y, 1e-9);
      }
    }
  }
  // And the pair passes the pipeline's geometry checks with the true baseline.
  StereoGeometry geometry;
  ASSERT_TRUE(stereoGeometryFromCameraInfo(left_rect, right_rect, size, size, &geometry).ok());
  EXPECT_NEAR(geometry.baseline, baseline, 1e-12);
  EXPECT_NEAR(geometry.cx_right, truth.right.P[2], 1e-9);
}

TEST(AffineCameraInfo, ARawCalibrationThatContradictsTheCorrectionIsReported) {
  const cv::Size size(640, 480);
  const auto pair = test_fixtures::stereoPair(size.width, size.height, 500, 500, 319.5, 319.5, 239.5, 0.1);
  AffineCorrection correction;
  correction.ty = 6.0;  // the rows are 6 px apart, but the calibration says they are aligned
  sensor_msgs::CameraInfo left_rect, right_rect;
  std::string note;
  ASSERT_TRUE(affineRectifiedCameraInfos(pair.left, pair.right, correction, &left_rect, &right_rect, &note).ok());
  EXPECT_NE(note.find("principal point row 239.5 becomes 245.5"), std::string::npos) << note;
  EXPECT_NEAR(right_rect.P[6], 239.5, 1e-12);
}

TEST(AffineCameraInfo, BadInputIsRefusedWithTheReason) {
  const cv::Size size(640, 480);
  const auto pair = test_fixtures::stereoPair(size.width, size.height, 500, 500, 319.5, 319.5, 239.5, 0.1);
  sensor_msgs::CameraInfo left_rect, right_rect;
  AffineCorrection correction;
  correction.roll_degrees = 30.0;
  Status status = affineRectifiedCameraInfos(pair.left, pair.right, correction, &left_rect, &right_rect);
  EXPECT_NE(status.message().find("roll_degrees 30"), std::string::npos) << status.message();
  auto right = pair.right;
  right.width = 320;
  status = affineRectifiedCameraInfos(pair.left, right, AffineCorrection(), &left_rect, &right_rect);
  EXPECT_NE(status.message().find("sizes differ"), std::string::npos) << status.message();
  right = pair.right;
  right.P[3] = NAN;
  status = affineRectifiedCameraInfos(pair.left, right, AffineCorrection(), &left_rect, &right_rect);
  EXPECT_NE(status.message().find("right camera_info has P[3] = nan"), std::string::npos) << status.message();
}

}  // namespace
}  // namespace embedded_stereo
