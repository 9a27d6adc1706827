// Geometric disparity -> REP 118 depth: 32FC1 metres (NaN invalid) and 16UC1 millimetres
// (0 invalid), Z = f T / d.
#include <cmath>

#include <gtest/gtest.h>

#include "camera_info_fixtures.h"
#include "embedded_stereo/core/disparity.h"
#include "embedded_stereo/ros/depth_conversion.h"

namespace embedded_stereo {
namespace {

constexpr double kFx = 500.0, kBaseline = 0.12;

StereoGeometry geometry(cv::Size size) {
  // Principal point at the centre of the small test images (a calibration whose principal
  // point lies far outside the image is refused).
  const double cx = (size.width - 1) / 2.0, cy = (size.height - 1) / 2.0;
  auto pair = test_fixtures::stereoPair(size.width, size.height, kFx, kFx, cx, cx, cy, kBaseline);
  StereoGeometry g;
  EXPECT_TRUE(stereoGeometryFromCameraInfo(pair.left, pair.right, size, size, &g).ok());
  return g;
}

// A 4x3 disparity with valid, NaN, zero and negative values.
cv::Mat sampleDisparity() {
  cv::Mat d(3, 4, CV_32FC1);
  d.at<float>(0, 0) = 60.0f;    // Z = 1 m
  d.at<float>(0, 1) = 7.5f;     // Z = 8 m
  d.at<float>(0, 2) = 0.25f;    // Z = 240 m: beyond 16-bit millimetres
  d.at<float>(0, 3) = 33.3f;
  d.at<float>(1, 0) = kInvalidDisparity;
  d.at<float>(1, 1) = 0.0f;
  d.at<float>(1, 2) = -3.0f;
  d.at<float>(1, 3) = 1.0f;
  d.row(2).setTo(12.0f);
  return d;
}

TEST(DepthConversion, Metres32FIsFTOverDWithNaNInvalid) {
  const cv::Mat d = sampleDisparity();
  sensor_msgs::Image depth;
  std_msgs::Header header;
  header.frame_id = "left_optical";
  ASSERT_TRUE(toDepthImage(d, geometry(d.size()), DepthEncoding::kMetres32F, header, &depth).ok());
  EXPECT_EQ(depth.encoding, "32FC1");
  EXPECT_EQ(depth.header.frame_id, "left_optical");
  ASSERT_EQ(depth.step, 16u);
  const cv::Mat z(3, 4, CV_32FC1, depth.data.data(), depth.step);
  for (int y = 0; y < 3; ++y) {
    for (int x = 0; x < 4; ++x) {
      const float disparity = d.at<float>(y, x);
      if (disparity > 0.0f) {
        EXPECT_NEAR(z.at<float>(y, x), kFx * kBaseline / disparity, 1e-4) << x << "," << y;
      } else {
        EXPECT_TRUE(std::isnan(z.at<float>(y, x))) << x << "," << y;
      }
    }
  }
  EXPECT_NEAR(z.at<float>(0, 0), 1.0f, 1e-6);
}

TEST(DepthConversion, Millimetres16UIsRoundedWithZeroInvalid) {
  const cv::Mat d = sampleDisparity();
  sensor_msgs::Image depth;
  ASSERT_TRUE(toDepthImage(d, geometry(d.size()), DepthEncoding::kMillimetres16U, {}, &depth).ok());
  EXPECT_EQ(depth.encoding, "16UC1");
  ASSERT_EQ(depth.step, 8u);
  const cv::Mat mm(3, 4, CV_16UC1, depth.data.data(), depth.step);
  EXPECT_EQ(mm.at<uint16_t>(0, 0), 1000);
  EXPECT_EQ(mm.at<uint16_t>(0, 1), 8000);
  EXPECT_EQ(mm.at<uint16_t>(0, 2), 0);  // 240 m does not fit
  EXPECT_EQ(mm.at<uint16_t>(0, 3), static_cast<uint16_t>(std::lround(60000.0 / 33.3)));
  EXPECT_EQ(mm.at<uint16_t>(1, 0), 0);
  EXPECT_EQ(mm.at<uint16_t>(1, 1), 0);
  EXPECT_EQ(mm.at<uint16_t>(1, 2), 0);
  EXPECT_EQ(mm.at<uint16_t>(1, 3), 60000);
  EXPECT_EQ(mm.at<uint16_t>(2, 2), 5000);
}

TEST(DepthConversion, ParsesEncodingNames) {
  DepthEncoding encoding;
  ASSERT_TRUE(parseDepthEncoding("16UC1", &encoding).ok());
  EXPECT_EQ(encoding, DepthEncoding::kMillimetres16U);
  ASSERT_TRUE(parseDepthEncoding("32FC1", &encoding).ok());
  EXPECT_EQ(encoding, DepthEncoding::kMetres32F);
  const Status status = parseDepthEncoding("mono16", &encoding);
  ASSERT_FALSE(status.ok());
  EXPECT_NE(status.message().find("32FC1"), std::string::npos);
}

TEST(DepthConversion, RejectsSizeMismatchWithCalibration) {
  sensor_msgs::Image depth;
  EXPECT_FALSE(toDepthImage(cv::Mat(3, 4, CV_32FC1, cv::Scalar(1.0f)), geometry(cv::Size(5, 3)),
                            DepthEncoding::kMetres32F, {}, &depth)
                   .ok());
}

// depth/camera_info is the rectified left camera: a raw calibration (distortion, rectifying
// rotation, K of the raw camera) becomes K = P's 3x3, D = 0, R = I, with the depth's header.
TEST(DepthConversion, DepthCameraInfoIsTheRectifiedLeftCamera) {
  sensor_msgs::CameraInfo raw = test_fixtures::rectifiedInfo(640, 480, 510.0, 508.0, 318.0, 242.0, 0.0, "raw");
  raw.D = {-0.28, 0.07, 0.001, -0.0002, 0.0};
  raw.K = {530.0, 0, 322.0, 0, 529.0, 236.0, 0, 0, 1};
  raw.R = {0.9998, 0.0175, 0, -0.0175, 0.9998, 0, 0, 0, 1};
  raw.binning_x = 2;
  std_msgs::Header header;
  header.stamp.fromNSec(1234567890123ull);
  header.frame_id = "left_camera_optical_frame";
  sensor_msgs::CameraInfo info;
  toDepthCameraInfo(raw, header, 640, 480, &info);
  EXPECT_EQ(info.header.stamp, header.stamp);
  EXPECT_EQ(info.header.frame_id, header.frame_id);
  EXPECT_EQ(info.width, 640u);
  EXPECT_EQ(info.height, 480u);
  EXPECT_EQ(info.distortion_model, "plumb_bob");
  EXPECT_EQ(info.D, std::vector<double>(5, 0.0));
  const boost::array<double, 9> k = {510.0, 0, 318.0, 0, 508.0, 242.0, 0, 0, 1};
  const boost::array<double, 9> identity = {1, 0, 0, 0, 1, 0, 0, 0, 1};
  EXPECT_EQ(info.K, k);
  EXPECT_EQ(info.R, identity);
  EXPECT_EQ(info.P, raw.P);
  EXPECT_EQ(info.binning_x, 2u);
}

}  // namespace
}  // namespace embedded_stereo
