// Geometric disparity + colour -> organized PointCloud2 against known geometry.
#include <cmath>
#include <cstring>

#include <gtest/gtest.h>
#include <sensor_msgs/point_cloud2_iterator.h>

#include "camera_info_fixtures.h"
#include "embedded_stereo/core/disparity.h"
#include "embedded_stereo/ros/point_cloud_conversion.h"

namespace embedded_stereo {
namespace {

constexpr int kWidth = 40, kHeight = 30;
constexpr double kFx = 320.0, kFy = 300.0, kCx = 18.5, kCy = 14.0, kBaseline = 0.09;

StereoGeometry geometry() {
  // Verged: cx_r differs; the disparity given here is already geometric, so cx_r must not
  // enter the cloud.
  auto pair = test_fixtures::stereoPair(kWidth, kHeight, kFx, kFy, kCx, kCx - 7.0, kCy, kBaseline);
  StereoGeometry g;
  const cv::Size size(kWidth, kHeight);
  EXPECT_TRUE(stereoGeometryFromCameraInfo(pair.left, pair.right, size, size, &g).ok());
  return g;
}

// Disparity of a plane Z = 2 + 0.05 u metres seen by the rig, NaN in the first row.
cv::Mat planeDisparity() {
  cv::Mat d(kHeight, kWidth, CV_32FC1);
  for (int v = 0; v < kHeight; ++v) {
    for (int u = 0; u < kWidth; ++u) {
      d.at<float>(v, u) = v == 0 ? kInvalidDisparity : static_cast<float>(kFx * kBaseline / (2.0 + 0.05 * u));
    }
  }
  return d;
}

uint32_t rgbBits(float packed) {
  uint32_t bits;
  std::memcpy(&bits, &packed, sizeof(bits));
  return bits;
}

TEST(PointCloudConversion, OrganizedLayoutWithRvizFields) {
  sensor_msgs::PointCloud2 cloud;
  cv::Mat colour(kHeight, kWidth, CV_8UC3, cv::Scalar(1, 2, 3));
  std_msgs::Header header;
  header.frame_id = "left_optical";
  ASSERT_TRUE(toPointCloud(planeDisparity(), colour, PixelEncoding::kBgr8, geometry(), header,
                           &cloud).ok());
  EXPECT_EQ(cloud.header.frame_id, "left_optical");
  EXPECT_EQ(cloud.width, static_cast<uint32_t>(kWidth));
  EXPECT_EQ(cloud.height, static_cast<uint32_t>(kHeight));
  EXPECT_FALSE(cloud.is_dense);
  EXPECT_EQ(cloud.point_step, 16u);
  EXPECT_EQ(cloud.row_step, 16u * kWidth);
  ASSERT_EQ(cloud.fields.size(), 4u);
  const char* names[] = {"x", "y", "z", "rgb"};
  for (int i = 0; i < 4; ++i) {
    EXPECT_EQ(cloud.fields[i].name, names[i]);
    EXPECT_EQ(cloud.fields[i].offset, static_cast<uint32_t>(4 * i));
    EXPECT_EQ(cloud.fields[i].datatype, sensor_msgs::PointField::FLOAT32);
    EXPECT_EQ(cloud.fields[i].count, 1u);
  }
  EXPECT_EQ(cloud.data.size(), 16u * kWidth * kHeight);
}

TEST(PointCloudConversion, PointsLieOnTheKnownPlane) {
  sensor_msgs::PointCloud2 cloud;
  cv::Mat colour(kHeight, kWidth, CV_8UC1, cv::Scalar(9));
  ASSERT_TRUE(toPointCloud(planeDisparity(), colour, PixelEncoding::kMono8, geometry(), {}, &cloud)
                  .ok());
  sensor_msgs::PointCloud2ConstIterator<float> x(cloud, "x"), y(cloud, "y"), z(cloud, "z");
  for (int v = 0; v < kHeight; ++v) {
    for (int u = 0; u < kWidth; ++u, ++x, ++y, ++z) {
      if (v == 0) {
        EXPECT_TRUE(std::isnan(*x) && std::isnan(*y) && std::isnan(*z)) << u;
        continue;
      }
      const double depth = 2.0 + 0.05 * u;
      ASSERT_NEAR(*z, depth, 1e-5 * depth) << u << "," << v;
      EXPECT_NEAR(*x, (u - kCx) * depth / kFx, 1e-5) << u << "," << v;
      EXPECT_NEAR(*y, (v - kCy) * depth / kFy, 1e-5) << u << "," << v;
    }
  }
}

TEST(PointCloudConversion, NonPositiveDisparityIsNaN) {
  cv::Mat d(kHeight, kWidth, CV_32FC1, cv::Scalar(0.0f));
  d.at<float>(5, 5) = -1.0f;
  sensor_msgs::PointCloud2 cloud;
  cv::Mat colour(kHeight, kWidth, CV_8UC1, cv::Scalar(0));
  ASSERT_TRUE(toPointCloud(d, colour, PixelEncoding::kMono8, geometry(), {}, &cloud).ok());
  sensor_msgs::PointCloud2ConstIterator<float> z(cloud, "z");
  for (int i = 0; i < kWidth * kHeight; ++i, ++z) ASSERT_TRUE(std::isnan(*z)) << i;
}

TEST(PointCloudConversion, RgbIsPackedAsRvizReadsIt) {
  const cv::Mat d(kHeight, kWidth, CV_32FC1, cv::Scalar(10.0f));
  struct Case {
    PixelEncoding encoding;
    cv::Mat image;
  } cases[] = {
      {PixelEncoding::kRgb8, cv::Mat(kHeight, kWidth, CV_8UC3, cv::Scalar(0x12, 0x34, 0x56))},
      {PixelEncoding::kBgr8, cv::Mat(kHeight, kWidth, CV_8UC3, cv::Scalar(0x56, 0x34, 0x12))},
      {PixelEncoding::kRgba8, cv::Mat(kHeight, kWidth, CV_8UC4, cv::Scalar(0x12, 0x34, 0x56, 0xff))},
      {PixelEncoding::kBgra8, cv::Mat(kHeight, kWidth, CV_8UC4, cv::Scalar(0x56, 0x34, 0x12, 0xff))},
  };
  for (const Case& c : cases) {
    sensor_msgs::PointCloud2 cloud;
    ASSERT_TRUE(toPointCloud(d, c.image, c.encoding, geometry(), {}, &cloud).ok());
    sensor_msgs::PointCloud2ConstIterator<float> rgb(cloud, "rgb");
    EXPECT_EQ(rgbBits(*rgb), 0x123456u) << toString(c.encoding);
    // The same bytes through rviz's r, g, b view of the field.
    sensor_msgs::PointCloud2ConstIterator<uint8_t> r(cloud, "rgb");
    EXPECT_EQ(r[0], 0x56);  // b
    EXPECT_EQ(r[1], 0x34);  // g
    EXPECT_EQ(r[2], 0x12);  // r
  }
  sensor_msgs::PointCloud2 cloud;
  ASSERT_TRUE(toPointCloud(d, cv::Mat(kHeight, kWidth, CV_16UC1, cv::Scalar(0xAB00)),
                           PixelEncoding::kMono16, geometry(), {}, &cloud).ok());
  sensor_msgs::PointCloud2ConstIterator<float> rgb(cloud, "rgb");
  EXPECT_EQ(rgbBits(*rgb), 0xABABABu);
}

TEST(PointCloudConversion, RejectsColourOfAnotherSizeOrType) {
  sensor_msgs::PointCloud2 cloud;
  const cv::Mat d(kHeight, kWidth, CV_32FC1, cv::Scalar(10.0f));
  const Status size = toPointCloud(d, cv::Mat(kHeight, kWidth / 2, CV_8UC3), PixelEncoding::kBgr8,
                                   geometry(), {}, &cloud);
  ASSERT_FALSE(size.ok());
  EXPECT_NE(size.message().find("colour image is 20x30"), std::string::npos) << size.message();
  EXPECT_FALSE(toPointCloud(d, cv::Mat(kHeight, kWidth, CV_8UC1), PixelEncoding::kBgr8, geometry(),
                            {}, &cloud).ok());
}

}  // namespace
}  // namespace embedded_stereo
