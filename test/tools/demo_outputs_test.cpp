// Demo outputs: colour maps, percentiles, PLY files and the summary forms.
#include "embedded_stereo/tools/demo_outputs.h"

#include <cmath>
#include <cstring>
#include <fstream>
#include <iterator>
#include <limits>

#include <gtest/gtest.h>

#include "tool_test_support.h"

namespace embedded_stereo {
namespace tools {
namespace {

constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();

TEST(DemoOutputsTest, ColourMapIsBlackForInvalidAndBlueToRed) {
  cv::Mat v = (cv::Mat_<float>(1, 3) << 0.0f, kNaN, 10.0f);
  const cv::Mat c = colourMap(v, 0, 10);
  ASSERT_EQ(c.type(), CV_8UC3);
  EXPECT_EQ(c.at<cv::Vec3b>(0, 1), cv::Vec3b(0, 0, 0));
  const cv::Vec3b low = c.at<cv::Vec3b>(0, 0), high = c.at<cv::Vec3b>(0, 2);
  EXPECT_GT(low[0], low[2]);    // blue
  EXPECT_GT(high[2], high[0]);  // red
  const cv::Mat inverted = colourMap(v, 0, 10, true);
  EXPECT_EQ(inverted.at<cv::Vec3b>(0, 0), high);
}

TEST(DemoOutputsTest, PercentilesSkipNonFiniteValues) {
  cv::Mat v(1, 101, CV_32FC1);
  for (int i = 0; i <= 100; ++i) v.at<float>(0, i) = static_cast<float>(i);
  v.at<float>(0, 50) = kNaN;
  double low, high;
  ASSERT_TRUE(finitePercentiles(v, 0, 100, &low, &high));
  EXPECT_EQ(low, 0);
  EXPECT_EQ(high, 100);
  EXPECT_FALSE(finitePercentiles(cv::Mat(2, 2, CV_32FC1, cv::Scalar(kNaN)), 2, 98, &low, &high));
}

TEST(DemoOutputsTest, PlyHoldsOnlyFinitePointsWithRgb) {
  tool_testing::TemporaryFolder folder("demo_outputs_test");
  cv::Mat xyz(1, 3, CV_32FC3, cv::Scalar(1, 2, 3));
  xyz.at<cv::Vec3f>(0, 1)[2] = kNaN;
  cv::Mat bgr(1, 3, CV_8UC3, cv::Scalar(10, 20, 30));
  int points = 0;
  ASSERT_TRUE(writePly(folder.file("p.ply"), xyz, bgr, &points).ok());
  EXPECT_EQ(points, 2);
  std::ifstream in(folder.file("p.ply"), std::ios::binary);
  const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const auto end = bytes.find("end_header\n");
  ASSERT_NE(end, std::string::npos);
  EXPECT_NE(bytes.find("element vertex 2\n"), std::string::npos);
  const std::string body = bytes.substr(end + 11);
  ASSERT_EQ(body.size(), 2u * 15u);
  float x;
  std::memcpy(&x, body.data(), 4);
  EXPECT_EQ(x, 1.0f);
  EXPECT_EQ(static_cast<uint8_t>(body[12]), 30);  // red first
  EXPECT_EQ(static_cast<uint8_t>(body[14]), 10);
  EXPECT_FALSE(writePly(folder.file("q.ply"), cv::Mat(1, 3, CV_32FC1), bgr).ok());
}

TEST(DemoOutputsTest, SummaryStatisticsAndForms) {
  const SampleSummary s = summarize({4, 1, 3, 2});
  EXPECT_EQ(s.count, 4);
  EXPECT_DOUBLE_EQ(s.mean, 2.5);
  EXPECT_DOUBLE_EQ(s.median, 2.5);
  EXPECT_DOUBLE_EQ(s.max, 4);
  EXPECT_EQ(summarize({}).count, 0);
  DemoSummary d;
  d.disparity_frames = 7;
  d.bad_pixel_rate = 0.125;
  d.backend = "cpu";
  const std::string json = toJson(d);
  EXPECT_NE(json.find("\"disparity_frames\": 7,"), std::string::npos) << json;
  EXPECT_NE(json.find("\"bad_pixel_rate\": 0.125,"), std::string::npos) << json;
  EXPECT_NE(json.find("\"backend\": \"cpu\""), std::string::npos) << json;
  EXPECT_EQ(json.front(), '{');
  const std::string text = toText(d);
  EXPECT_NE(text.find("bad_pixel_rate:"), std::string::npos) << text;
}

}  // namespace
}  // namespace tools
}  // namespace embedded_stereo
