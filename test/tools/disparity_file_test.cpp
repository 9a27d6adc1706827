// .pfm and .png disparity files: layout on disk, invalid values, round trips.
#include "embedded_stereo/tools/disparity_file.h"

#include <cmath>
#include <cstring>
#include <fstream>
#include <iterator>
#include <limits>

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>

#include "tool_test_support.h"

namespace embedded_stereo {
namespace tools {
namespace {

cv::Mat sampleDisparity() {
  cv::Mat d(3, 4, CV_32FC1);
  for (int y = 0; y < 3; ++y)
    for (int x = 0; x < 4; ++x) d.at<float>(y, x) = 10.0f * y + x + 0.25f;
  d.at<float>(1, 2) = std::numeric_limits<float>::quiet_NaN();
  return d;
}

TEST(DisparityFileTest, PfmIsBottomUpLittleEndianWithInfForInvalid) {
  tool_testing::TemporaryFolder folder("disparity_file_test");
  const std::string path = folder.file("d.pfm");
  ASSERT_TRUE(writeDisparityFile(path, sampleDisparity()).ok());
  std::ifstream in(path, std::ios::binary);
  const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const std::string header = "Pf\n4 3\n-1\n";
  ASSERT_EQ(bytes.size(), header.size() + 12 * sizeof(float));
  EXPECT_EQ(bytes.substr(0, header.size()), header);
  float first;  // first stored value = bottom-left pixel
  std::memcpy(&first, bytes.data() + header.size(), sizeof(float));
  EXPECT_FLOAT_EQ(first, 20.25f);
  float invalid;  // row 1 (the middle row, stored second), column 2
  std::memcpy(&invalid, bytes.data() + header.size() + (4 + 2) * sizeof(float), sizeof(float));
  EXPECT_TRUE(std::isinf(invalid) && invalid > 0);
}

TEST(DisparityFileTest, PfmRoundTripsExactlyWithNaNForInvalid) {
  tool_testing::TemporaryFolder folder("disparity_file_test");
  const std::string path = folder.file("d.pfm");
  const cv::Mat d = sampleDisparity();
  ASSERT_TRUE(writeDisparityFile(path, d).ok());
  cv::Mat read;
  ASSERT_TRUE(readDisparityFile(path, &read).ok());
  ASSERT_EQ(read.size(), d.size());
  for (int y = 0; y < 3; ++y)
    for (int x = 0; x < 4; ++x) {
      if (std::isnan(d.at<float>(y, x))) EXPECT_TRUE(std::isnan(read.at<float>(y, x)));
      else EXPECT_EQ(read.at<float>(y, x), d.at<float>(y, x));
    }
}

TEST(DisparityFileTest, PngStoresDisparityTimes256AndZeroForInvalidOrUnrepresentable) {
  tool_testing::TemporaryFolder folder("disparity_file_test");
  const std::string path = folder.file("d.png");
  cv::Mat d = sampleDisparity();
  d.at<float>(0, 0) = -3.0f;   // negative: not representable
  d.at<float>(0, 1) = 300.0f;  // >= 256: not representable
  int lost = -1;
  ASSERT_TRUE(writeDisparityFile(path, d, &lost).ok());
  EXPECT_EQ(lost, 2);
  const cv::Mat png = cv::imread(path, cv::IMREAD_UNCHANGED);
  ASSERT_EQ(png.type(), CV_16UC1);
  EXPECT_EQ(png.at<uint16_t>(2, 3), static_cast<uint16_t>(23.25 * 256));
  EXPECT_EQ(png.at<uint16_t>(1, 2), 0);
  EXPECT_EQ(png.at<uint16_t>(0, 0), 0);
  EXPECT_EQ(png.at<uint16_t>(0, 1), 0);
  cv::Mat read;
  ASSERT_TRUE(readDisparityFile(path, &read).ok());
  EXPECT_FLOAT_EQ(read.at<float>(2, 3), 23.25f);
  EXPECT_TRUE(std::isnan(read.at<float>(1, 2)));
}

TEST(DisparityFileTest, RefusesOtherExtensionsTypesAndMissingFiles) {
  tool_testing::TemporaryFolder folder("disparity_file_test");
  EXPECT_FALSE(writeDisparityFile(folder.file("d.jpg"), sampleDisparity()).ok());
  EXPECT_FALSE(writeDisparityFile(folder.file("d.png"), cv::Mat(3, 3, CV_8UC1)).ok());
  EXPECT_FALSE(writeDisparityFile(folder.file("d.png"), cv::Mat()).ok());
  cv::Mat read;
  EXPECT_FALSE(readDisparityFile(folder.file("missing.pfm"), &read).ok());
  std::ofstream(folder.file("junk.pfm")) << "P6\n1 1\n255\n";
  EXPECT_FALSE(readDisparityFile(folder.file("junk.pfm"), &read).ok());
  std::ofstream(folder.file("short.pfm")) << "Pf\n10 10\n-1\n1234";
  EXPECT_FALSE(readDisparityFile(folder.file("short.pfm"), &read).ok());
  EXPECT_TRUE(isDisparityFileName("a/b.PFM"));
  EXPECT_FALSE(isDisparityFileName("a/b.tiff"));
}

}  // namespace
}  // namespace tools
}  // namespace embedded_stereo
