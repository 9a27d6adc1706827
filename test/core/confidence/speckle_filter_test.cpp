// Speckle filter: constructed regions, and equality with cv::filterSpeckles (StereoBM's).
#include <gtest/gtest.h>

#include <random>

#include <opencv2/calib3d.hpp>

#include "embedded_stereo/core/confidence/speckle_filter.h"
#include "embedded_stereo/core/disparity.h"

namespace embedded_stereo {
namespace {

cv::Mat keepOf(const cv::Mat& disparity_fixed) {
  cv::Mat keep = disparity_fixed != kInvalidDisparity16;
  return keep / 255;
}

TEST(SpeckleFilter, RemovesSmallRegionsOnly) {
  // 6x8 background at 2 px, a 2x2 island at 6 px and a 3x3 island at 9 px.
  cv::Mat d(6, 8, CV_16SC1, cv::Scalar(2 * kSubpixelScale));
  d(cv::Rect(1, 1, 2, 2)).setTo(6 * kSubpixelScale);
  d(cv::Rect(4, 2, 3, 3)).setTo(9 * kSubpixelScale);
  cv::Mat keep = keepOf(d);
  SpeckleFilter filter;
  EXPECT_EQ(filter.apply(d, 4, kSubpixelScale, &keep), 4);  // region of exactly 4 goes
  EXPECT_EQ(keep.at<uint8_t>(1, 1), 0);
  EXPECT_EQ(keep.at<uint8_t>(3, 5), 1);
  EXPECT_EQ(keep.at<uint8_t>(0, 0), 1);
  keep = keepOf(d);
  EXPECT_EQ(filter.apply(d, 9, kSubpixelScale, &keep), 13);
}

TEST(SpeckleFilter, RangeJoinsGradualSlopes) {
  // A row rising by 0.5 px per pixel is one region with range 0.5 px, but single pixels with
  // range 0.25 px.
  cv::Mat d(1, 10, CV_16SC1);
  for (int x = 0; x < 10; ++x) d.at<int16_t>(0, x) = static_cast<int16_t>(x * kSubpixelScale / 2);
  SpeckleFilter filter;
  cv::Mat keep = keepOf(d);
  EXPECT_EQ(filter.apply(d, 5, kSubpixelScale / 2, &keep), 0);
  EXPECT_EQ(filter.apply(d, 5, kSubpixelScale / 4, &keep), 10);
}

TEST(SpeckleFilter, InvalidPixelsSeparateRegions) {
  cv::Mat d(1, 7, CV_16SC1, cv::Scalar(3 * kSubpixelScale));
  d.at<int16_t>(0, 3) = kInvalidDisparity16;
  cv::Mat keep = keepOf(d);
  SpeckleFilter filter;
  EXPECT_EQ(filter.apply(d, 3, 0, &keep), 6);
}

TEST(SpeckleFilter, EqualsOpenCvFilterSpeckles) {
  std::mt19937 rng(3);
  SpeckleFilter filter;
  for (int trial = 0; trial < 20; ++trial) {
    const int rows = 10 + trial, cols = 13 + 2 * trial;
    cv::Mat d(rows, cols, CV_16SC1);
    for (int y = 0; y < rows; ++y) {
      for (int x = 0; x < cols; ++x) {
        // Piecewise-flat noise so regions of many sizes appear.
        const int base = ((x / 4) + (y / 3)) % 5;
        d.at<int16_t>(y, x) = rng() % 9 == 0 ? kInvalidDisparity16
                                             : static_cast<int16_t>(base * 16 + rng() % 24);
      }
    }
    const int max_size = 1 + trial * 3, max_diff = 8 + trial % 10;
    cv::Mat expected = d.clone();
    cv::filterSpeckles(expected, kInvalidDisparity16, max_size, max_diff);
    cv::Mat keep = keepOf(d);
    const int removed = filter.apply(d, max_size, max_diff, &keep);
    EXPECT_EQ(removed, cv::countNonZero(keepOf(d)) - cv::countNonZero(keepOf(expected)));
    cv::Mat expected_keep = keepOf(expected);
    ASSERT_EQ(cv::norm(keep, expected_keep, cv::NORM_INF), 0.0) << "trial " << trial;
  }
}

}  // namespace
}  // namespace embedded_stereo
