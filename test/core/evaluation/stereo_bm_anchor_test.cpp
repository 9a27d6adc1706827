// StereoBmAnchor: stereo_image_proc's defaults, option checks, and the conversion of StereoBM's
// 1/16-pixel output on a pair with a known constant disparity.
#include <cmath>

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include "embedded_stereo/core/evaluation/stereo_bm_anchor.h"

namespace embedded_stereo {
namespace {

TEST(StereoBmAnchorTest, DefaultsAreStereoImageProcs) {
  const StereoBmOptions o;
  EXPECT_EQ(o.prefilter_size, 9);
  EXPECT_EQ(o.prefilter_cap, 31);
  EXPECT_EQ(o.correlation_window_size, 15);
  EXPECT_EQ(o.min_disparity, 0);
  EXPECT_EQ(o.disparity_range, 64);
  EXPECT_EQ(o.uniqueness_ratio, 15);
  EXPECT_EQ(o.texture_threshold, 10);
  EXPECT_EQ(o.speckle_size, 100);
  EXPECT_EQ(o.speckle_range, 4);
  EXPECT_EQ(o.prefilter_type, cv::StereoBM::PREFILTER_XSOBEL);
  EXPECT_EQ(o.disp12_max_diff, -1);
}

TEST(StereoBmAnchorTest, RefusesInvalidOptionsAndKeepsThePrevious) {
  StereoBmAnchor anchor;
  StereoBmOptions o;
  o.correlation_window_size = 14;
  EXPECT_FALSE(anchor.setOptions(o).ok());
  o = StereoBmOptions();
  o.disparity_range = 40;
  const Status s = anchor.setOptions(o);
  EXPECT_FALSE(s.ok());
  EXPECT_NE(s.message().find("disparity_range"), std::string::npos) << s.message();
  EXPECT_EQ(anchor.options().disparity_range, 64);
}

TEST(StereoBmAnchorTest, FindsAKnownShiftInPixels) {
  // Smooth random texture; the right view is the left one shifted by 12 pixels.
  cv::Mat noise(120, 200, CV_8UC1);
  cv::RNG rng(7);
  rng.fill(noise, cv::RNG::UNIFORM, 0, 256);
  cv::Mat left;
  cv::GaussianBlur(noise, left, cv::Size(3, 3), 0.8);
  const int shift = 12;
  cv::Mat right = cv::Mat::zeros(left.size(), CV_8UC1);
  left(cv::Rect(shift, 0, left.cols - shift, left.rows)).copyTo(right(cv::Rect(0, 0, left.cols - shift, left.rows)));

  StereoBmAnchor anchor;
  cv::Mat disparity;
  ASSERT_TRUE(anchor.compute(left, right, &disparity).ok());
  ASSERT_EQ(disparity.type(), CV_32FC1);
  int valid = 0, correct = 0;
  for (int y = 20; y < 100; ++y) {
    for (int x = 80; x < 180; ++x) {
      const float d = disparity.at<float>(y, x);
      if (!std::isfinite(d)) continue;
      ++valid;
      if (std::abs(d - shift) <= 0.5f) ++correct;
    }
  }
  EXPECT_GT(valid, 7000);
  EXPECT_GT(correct, valid * 0.95);
  // StereoBM leaves the first min_disparity + range - 1 columns without a disparity.
  EXPECT_FALSE(std::isfinite(disparity.at<float>(60, 10)));
}

TEST(StereoBmAnchorTest, RejectsBadImages) {
  StereoBmAnchor anchor;
  cv::Mat disparity;
  EXPECT_FALSE(anchor.compute(cv::Mat::zeros(50, 80, CV_8UC3), cv::Mat::zeros(50, 80, CV_8UC3), &disparity).ok());
  EXPECT_FALSE(anchor.compute(cv::Mat::zeros(50, 80, CV_8UC1), cv::Mat::zeros(50, 81, CV_8UC1), &disparity).ok());
  EXPECT_FALSE(anchor.compute(cv::Mat::zeros(10, 80, CV_8UC1), cv::Mat::zeros(10, 80, CV_8UC1), &disparity).ok());
  EXPECT_FALSE(anchor.compute(cv::Mat::zeros(50, 80, CV_8UC1), cv::Mat::zeros(50, 80, CV_8UC1), nullptr).ok());
}

}  // namespace
}  // namespace embedded_stereo
