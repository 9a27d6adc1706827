// Float pixel disparity -> stereo_msgs/DisparityImage: geometric disparity (principal-point
// offset applied once), f and T, valid_window from the real output, range and delta_d.
#include <cmath>

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include "camera_info_fixtures.h"
#include "embedded_stereo/backends/cpu_backend.h"
#include "embedded_stereo/core/disparity.h"
#include "embedded_stereo/ros/depth_conversion.h"
#include "embedded_stereo/ros/disparity_image_conversion.h"
#include "../support/test_data.h"

namespace embedded_stereo {
namespace {

StereoGeometry geometryOf(double cx_left, double cx_right, cv::Size size = cv::Size(64, 48)) {
  auto pair = test_fixtures::stereoPair(size.width, size.height, 400.0, 400.0, cx_left, cx_right,
                                        24.0, 0.1);
  StereoGeometry geometry;
  EXPECT_TRUE(stereoGeometryFromCameraInfo(pair.left, pair.right, size, size, &geometry).ok());
  return geometry;
}

float at(const stereo_msgs::DisparityImage& message, int x, int y) {
  cv::Mat view;
  EXPECT_TRUE(viewDisparityImage(message, &view).ok());
  return view.at<float>(y, x);
}

TEST(DisparityImageConversion, ParallelRigKeepsPixelDisparity) {
  cv::Mat pixel(48, 64, CV_32FC1, cv::Scalar(kInvalidDisparity));
  pixel(cv::Rect(10, 5, 20, 10)).setTo(12.25f);
  std_msgs::Header header;
  header.frame_id = "left_optical";
  header.stamp = ros::Time(3, 4);
  stereo_msgs::DisparityImage message;
  ASSERT_TRUE(toDisparityImage(pixel, geometryOf(32.0, 32.0), {0, 64, true}, header, &message).ok());
  EXPECT_EQ(message.header.frame_id, "left_optical");
  EXPECT_EQ(message.image.header.stamp, ros::Time(3, 4));
  EXPECT_EQ(message.image.encoding, "32FC1");
  EXPECT_EQ(message.image.width, 64u);
  EXPECT_EQ(message.image.height, 48u);
  EXPECT_EQ(message.image.step, 64u * 4u);
  EXPECT_FLOAT_EQ(at(message, 10, 5), 12.25f);
  EXPECT_TRUE(std::isnan(at(message, 9, 5)));
  EXPECT_FLOAT_EQ(message.f, 400.0f);
  EXPECT_NEAR(message.T, 0.1f, 1e-7);
  EXPECT_FLOAT_EQ(message.min_disparity, 0.0f);
  EXPECT_FLOAT_EQ(message.max_disparity, 63.0f);
  EXPECT_FLOAT_EQ(message.delta_d, 1.0f / kSubpixelScale);
}

TEST(DisparityImageConversion, VergedRigOffsetIsAppliedExactlyOnce) {
  // cx_l - cx_r = 10: a point at pixel disparity 30 has geometric disparity 20.
  const StereoGeometry verged = geometryOf(40.0, 30.0);
  cv::Mat pixel(48, 64, CV_32FC1, cv::Scalar(30.0f));
  stereo_msgs::DisparityImage message;
  ASSERT_TRUE(toDisparityImage(pixel, verged, {16, 32, false}, {}, &message).ok());
  EXPECT_FLOAT_EQ(at(message, 20, 20), 20.0f);
  EXPECT_FLOAT_EQ(message.min_disparity, 6.0f);
  EXPECT_FLOAT_EQ(message.max_disparity, 37.0f);
  EXPECT_FLOAT_EQ(message.delta_d, 1.0f);

  // Depth from the published message: Z = f T / 20, the same as the parallel rig whose
  // pixel disparity is 20 (no second offset downstream).
  cv::Mat geometric;
  ASSERT_TRUE(viewDisparityImage(message, &geometric).ok());
  sensor_msgs::Image depth;
  ASSERT_TRUE(toDepthImage(geometric, verged, DepthEncoding::kMetres32F, {}, &depth).ok());
  const float z = reinterpret_cast<const float*>(depth.data.data())[20 * 64 + 20];
  EXPECT_NEAR(z, 400.0 * 0.1 / 20.0, 1e-6);
}

TEST(DisparityImageConversion, ValidWindowIsTheBoundingBoxOfValidPixels) {
  cv::Mat pixel(48, 64, CV_32FC1, cv::Scalar(kInvalidDisparity));
  pixel(cv::Rect(5, 3, 16, 8)).setTo(4.0f);  // x 5..20, y 3..10
  pixel.at<float>(30, 40) = 7.0f;             // isolated valid pixel
  stereo_msgs::DisparityImage message;
  ASSERT_TRUE(toDisparityImage(pixel, geometryOf(32, 32), {0, 16, false}, {}, &message).ok());
  EXPECT_EQ(message.valid_window.x_offset, 5u);
  EXPECT_EQ(message.valid_window.y_offset, 3u);
  EXPECT_EQ(message.valid_window.width, 36u);   // 5..40
  EXPECT_EQ(message.valid_window.height, 28u);  // 3..30
}

TEST(DisparityImageConversion, NoValidPixelGivesAnEmptyValidWindow) {
  cv::Mat pixel(48, 64, CV_32FC1, cv::Scalar(kInvalidDisparity));
  stereo_msgs::DisparityImage message;
  message.valid_window.width = 99;  // reused message: must be cleared
  ASSERT_TRUE(toDisparityImage(pixel, geometryOf(32, 32), {0, 16, false}, {}, &message).ok());
  EXPECT_EQ(message.valid_window.width, 0u);
  EXPECT_EQ(message.valid_window.height, 0u);
}

TEST(DisparityImageConversion, ValidWindowOfRealMatcherOutput) {
  const cv::Mat left = testing_support::randomImage(48, 80, CV_8UC1, 7);
  cv::Mat right;
  const cv::Mat shift = (cv::Mat_<double>(2, 3) << 1, 0, -6, 0, 1, 0);  // x_r = x_l - 6
  cv::warpAffine(left, right, shift, left.size(), cv::INTER_NEAREST, cv::BORDER_REPLICATE);
  CpuBackend backend;
  MatcherOptions options;
  options.window_size = 7;
  options.disparity_range = 16;
  ASSERT_TRUE(backend.configure(options).ok());
  MatchingEvidence evidence;
  ASSERT_TRUE(backend.compute(left, right, &evidence).ok());
  cv::Mat pixel;
  evidence.toFloatDisparity(&pixel);
  stereo_msgs::DisparityImage message;
  ASSERT_TRUE(toDisparityImage(pixel, geometryOf(40, 40, left.size()), {0, 16, true}, {}, &message)
                  .ok());
  // Brute-force bounding box of the valid output.
  cv::Mat valid = pixel == pixel;  // false for NaN
  const cv::Rect box = cv::boundingRect(valid);
  ASSERT_GT(box.area(), 0);
  EXPECT_EQ(static_cast<int>(message.valid_window.x_offset), box.x);
  EXPECT_EQ(static_cast<int>(message.valid_window.y_offset), box.y);
  EXPECT_EQ(static_cast<int>(message.valid_window.width), box.width);
  EXPECT_EQ(static_cast<int>(message.valid_window.height), box.height);
  // The window's border rows cannot be valid: the 7x7 window leaves the image there.
  EXPECT_GE(box.y, 3);
  EXPECT_LE(box.y + box.height, 48 - 3);
  EXPECT_NEAR(at(message, 40, 24), 6.0f, 0.5f);
}

TEST(DisparityImageConversion, RejectsWrongTypeAndSize) {
  stereo_msgs::DisparityImage message;
  EXPECT_FALSE(toDisparityImage(cv::Mat(48, 64, CV_16SC1, cv::Scalar(0)), geometryOf(32, 32),
                                {0, 16, false}, {}, &message)
                   .ok());
  const Status status = toDisparityImage(cv::Mat(10, 64, CV_32FC1, cv::Scalar(0)),
                                         geometryOf(32, 32), {0, 16, false}, {}, &message);
  ASSERT_FALSE(status.ok());
  EXPECT_NE(status.message().find("64x10"), std::string::npos) << status.message();
}

TEST(DisparityImageConversion, ViewRejectsWrongEncoding) {
  stereo_msgs::DisparityImage message;
  message.image.encoding = "16UC1";
  message.image.width = 2;
  message.image.height = 2;
  message.image.step = 4;
  message.image.data.resize(8);
  cv::Mat view;
  EXPECT_FALSE(viewDisparityImage(message, &view).ok());
}

}  // namespace
}  // namespace embedded_stereo
