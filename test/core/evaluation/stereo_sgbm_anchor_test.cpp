// The StereoSGBM anchor: finds a known shift on random texture; rejects bad options and input.
#include <cmath>

#include <gtest/gtest.h>

#include "../../support/test_data.h"
#include "embedded_stereo/core/evaluation/stereo_sgbm_anchor.h"

namespace embedded_stereo {
namespace {

TEST(StereoSgbmAnchor, FindsAConstantShift) {
  const cv::Mat right = testing_support::randomImage(60, 120, CV_8UC1, 3);
  cv::Mat left = right.clone();
  for (int x = 6; x < 120; ++x) right.col(x - 6).copyTo(left.col(x));
  StereoSgbmAnchor sgbm;
  StereoSgbmOptions o;
  o.disparity_range = 16;
  ASSERT_TRUE(sgbm.setOptions(o).ok());
  cv::Mat d;
  ASSERT_TRUE(sgbm.compute(left, right, &d).ok());
  ASSERT_EQ(d.type(), CV_32FC1);
  int exact = 0, interior = 0;
  for (int y = 10; y < 50; ++y) {
    for (int x = 30; x < 110; ++x) {
      ++interior;
      if (std::isfinite(d.at<float>(y, x)) && std::abs(d.at<float>(y, x) - 6.0f) < 0.25f) ++exact;
    }
  }
  EXPECT_GT(exact, 0.95 * interior);
  // Left of the search range there is no disparity: NaN, not a number below min_disparity.
  EXPECT_FALSE(std::isfinite(d.at<float>(30, 2)));
}

TEST(StereoSgbmAnchor, RejectsBadOptionsAndInput) {
  StereoSgbmAnchor sgbm;
  StereoSgbmOptions o;
  o.disparity_range = 20;
  EXPECT_FALSE(sgbm.setOptions(o).ok());
  o = StereoSgbmOptions();
  o.block_size = 4;
  EXPECT_FALSE(sgbm.setOptions(o).ok());
  o = StereoSgbmOptions();
  o.p2 = o.p1;
  EXPECT_FALSE(sgbm.setOptions(o).ok());
  EXPECT_EQ(sgbm.options().block_size, 5);  // unchanged after the failures
  cv::Mat d;
  EXPECT_FALSE(sgbm.compute(cv::Mat(10, 10, CV_8UC1), cv::Mat(10, 12, CV_8UC1), &d).ok());
  EXPECT_FALSE(sgbm.compute(cv::Mat(10, 10, CV_16UC1), cv::Mat(10, 10, CV_16UC1), &d).ok());
}

}  // namespace
}  // namespace embedded_stereo
