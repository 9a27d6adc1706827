// sensor_msgs/Image <-> cv::Mat, statistics message: accepted encodings, padded rows, errors.
#include <gtest/gtest.h>

#include "embedded_stereo/ros/image_conversion.h"
#include "embedded_stereo/ros/statistics_conversion.h"

namespace embedded_stereo {
namespace {

sensor_msgs::Image imageOf(const std::string& encoding, int width, int height, int step) {
  sensor_msgs::Image image;
  image.encoding = encoding;
  image.width = width;
  image.height = height;
  image.step = step;
  image.data.resize(static_cast<size_t>(step) * height);
  for (size_t i = 0; i < image.data.size(); ++i) image.data[i] = static_cast<uint8_t>(i);
  return image;
}

TEST(ImageConversion, EncodingNamesMapToCoreEncodings) {
  const std::pair<const char*, PixelEncoding> names[] = {
      {"mono8", PixelEncoding::kMono8}, {"mono16", PixelEncoding::kMono16},
      {"rgb8", PixelEncoding::kRgb8},   {"bgr8", PixelEncoding::kBgr8},
      {"rgba8", PixelEncoding::kRgba8}, {"bgra8", PixelEncoding::kBgra8}};
  for (const auto& name : names) {
    PixelEncoding encoding;
    ASSERT_TRUE(pixelEncodingFromName(name.first, &encoding).ok()) << name.first;
    EXPECT_EQ(encoding, name.second) << name.first;
  }
  PixelEncoding encoding;
  const Status status = pixelEncodingFromName("bayer_rggb8", &encoding);
  ASSERT_FALSE(status.ok());
  EXPECT_NE(status.message().find("bayer_rggb8"), std::string::npos) << status.message();
}

TEST(ImageConversion, ViewSharesPaddedRows) {
  const sensor_msgs::Image image = imageOf("bgr8", 5, 3, 20);  // 15 bytes + 5 padding
  cv::Mat view;
  PixelEncoding encoding;
  ASSERT_TRUE(viewImage(image, &view, &encoding).ok());
  EXPECT_EQ(encoding, PixelEncoding::kBgr8);
  EXPECT_EQ(view.type(), CV_8UC3);
  EXPECT_EQ(view.step, 20u);
  EXPECT_EQ(view.data, image.data.data());
  EXPECT_EQ(view.at<cv::Vec3b>(1, 0)[0], 20);
}

TEST(ImageConversion, ViewRejectsInconsistentLayout) {
  cv::Mat view;
  PixelEncoding encoding;
  sensor_msgs::Image image = imageOf("mono16", 5, 3, 8);  // step < 10
  EXPECT_FALSE(viewImage(image, &view, &encoding).ok());
  image = imageOf("mono8", 5, 3, 5);
  image.data.resize(14);
  EXPECT_FALSE(viewImage(image, &view, &encoding).ok());
  image = imageOf("mono8", 0, 0, 0);
  EXPECT_FALSE(viewImage(image, &view, &encoding).ok());
  image = imageOf("mono16", 4, 2, 9);  // odd step for 16-bit pixels
  EXPECT_FALSE(viewImage(image, &view, &encoding).ok());
}

TEST(ImageConversion, ToImageMessageCopiesRowsWithoutPadding) {
  cv::Mat big(4, 6, CV_32FC1);
  for (int i = 0; i < 24; ++i) big.at<float>(i / 6, i % 6) = static_cast<float>(i);
  const cv::Mat roi = big(cv::Rect(1, 1, 3, 2));  // not continuous
  sensor_msgs::Image image;
  std_msgs::Header header;
  header.frame_id = "f";
  toImageMessage(roi, "32FC1", header, &image);
  EXPECT_EQ(image.step, 12u);
  EXPECT_EQ(image.header.frame_id, "f");
  cv::Mat back;
  ASSERT_TRUE(viewImageAs(image, "32FC1", CV_32FC1, false, "x", &back).ok());
  EXPECT_EQ(back.at<float>(0, 0), 7.0f);
  EXPECT_EQ(back.at<float>(1, 2), 15.0f);
}

TEST(StatisticsConversion, CopiesCountsAndRejections) {
  ConfidenceStatistics statistics;
  statistics.pixels = 200;
  statistics.matched = 150;
  statistics.valid = 50;
  statistics.filled = 5;
  statistics.rejected = {{"left_right", 70}, {"uniqueness", 40}};
  FrameStatistics message;
  std_msgs::Header header;
  header.stamp = ros::Time(5, 0);
  toFrameStatistics(statistics, header, 3.0f, 1.5f, "cpu", &message);
  EXPECT_EQ(message.header.stamp, ros::Time(5, 0));
  EXPECT_EQ(message.pixels, 200u);
  EXPECT_EQ(message.matched, 150u);
  EXPECT_EQ(message.valid, 50u);
  EXPECT_EQ(message.filled, 5u);
  EXPECT_FLOAT_EQ(message.valid_fraction, 0.25f);
  ASSERT_EQ(message.check_names.size(), 2u);
  EXPECT_EQ(message.check_names[1], "uniqueness");
  EXPECT_EQ(message.rejected[0], 70u);
  EXPECT_FLOAT_EQ(message.matching_time_ms, 3.0f);
  EXPECT_FLOAT_EQ(message.filter_time_ms, 1.5f);
  EXPECT_EQ(message.backend, "cpu");
  ConfidenceStatistics empty;
  toFrameStatistics(empty, header, 0, 0, "cpu", &message);
  EXPECT_EQ(message.valid_fraction, 0.0f);
  EXPECT_TRUE(message.check_names.empty());
}

// Issue 7, fault 2: one 8000x8000 pair unloaded every nodelet. Frames beyond
// max_image_pixels are refused with the reason before any work.
TEST(ImageSize, FramesBeyondTheLimitAreRefusedWithTheReason) {
  EXPECT_TRUE(checkImageSize(3840, 2160, kDefaultMaxImagePixels, "left image").ok());
  EXPECT_TRUE(checkImageSize(4096, 2048, kDefaultMaxImagePixels, "left image").ok());  // exactly 8 Mi
  const Status refused = checkImageSize(8000, 8000, kDefaultMaxImagePixels, "left image");
  ASSERT_FALSE(refused.ok());
  EXPECT_EQ(refused.message(),
            "left image is 8000x8000 = 64000000 pixels, more than max_image_pixels 8388608 (raise "
            "the parameter to accept such frames)");
  EXPECT_FALSE(checkImageSize(4096, 2049, kDefaultMaxImagePixels, "x").ok());
  // No overflow for the largest sizes a message can state.
  EXPECT_FALSE(checkImageSize(0xFFFFFFFFu, 0xFFFFFFFFu, kDefaultMaxImagePixels, "x").ok());
  EXPECT_FALSE(checkImageSize(0x10000u, 0x10000u, int64_t(1) << 31, "x").ok());
  EXPECT_TRUE(checkImageSize(64, 48, 3072, "x").ok());
  EXPECT_FALSE(checkImageSize(64, 48, 3071, "x").ok());
}

}  // namespace
}  // namespace embedded_stereo
