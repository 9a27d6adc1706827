// evaluateDisparity on constructed maps whose counts are known by hand.
#include <cmath>
#include <limits>

#include <gtest/gtest.h>
#include <opencv2/core.hpp>

#include "embedded_stereo/core/evaluation/disparity_metrics.h"

namespace embedded_stereo {
namespace {

const float kNaN = std::numeric_limits<float>::quiet_NaN();

// One row of 8 pixels: gt 10 everywhere but pixel 7 (unknown).
struct Row {
  cv::Mat disparity = (cv::Mat_<float>(1, 8) << 10.0f, 10.5f, 11.0f, 11.25f, 7.0f, kNaN,
                       std::numeric_limits<float>::infinity(), 3.0f);
  cv::Mat gt = (cv::Mat_<float>(1, 8) << 10, 10, 10, 10, 10, 10, 10, 0);
};

TEST(DisparityMetricsTest, CountsBadValidAndEvaluatedPixels) {
  Row r;
  DisparityMetrics m;
  ASSERT_TRUE(evaluateDisparity(r.disparity, r.gt, cv::Mat(), 1.0, &m).ok());
  EXPECT_EQ(m.evaluated, 7);  // pixel 7 has unknown ground truth
  EXPECT_EQ(m.valid, 5);      // NaN and inf are invalid
  EXPECT_EQ(m.bad, 2);        // 1.25 and 3 exceed 1; an error of exactly 1 is not bad
  EXPECT_DOUBLE_EQ(m.density, 5.0 / 7.0);
  EXPECT_DOUBLE_EQ(m.bad_rate, 2.0 / 5.0);
  EXPECT_DOUBLE_EQ(m.bad_or_missing_rate, 4.0 / 7.0);
  EXPECT_DOUBLE_EQ(m.mean_abs_error, (0 + 0.5 + 1 + 1.25 + 3) / 5.0);
  EXPECT_NEAR(m.rms_error, std::sqrt((0.25 + 1 + 1.5625 + 9) / 5.0), 1e-12);
  // D1 needs an error above 3 px: the largest here is exactly 3.
  EXPECT_EQ(m.d1_bad, 0);
  EXPECT_EQ(m.d1_rate, 0.0);
  EXPECT_DOUBLE_EQ(m.d1_or_missing_rate, 2.0 / 7.0);  // the two invalid pixels
}

// KITTI's D1: bad when |d - gt| > 3 px AND |d - gt| > 5 % of gt.
struct D1Row {
  cv::Mat disparity = (cv::Mat_<float>(1, 10) << 104.0f, 106.0f, 105.0f, 23.5f, 22.9f, 17.0f,
                       16.5f, kNaN, 50.0f, 209.0f);
  cv::Mat gt = (cv::Mat_<float>(1, 10) << 100, 100, 100, 20, 20, 20, 20, 20, 0, 200);
};

TEST(DisparityMetricsTest, D1NeedsBothThreePixelsAndFivePercent) {
  D1Row r;
  DisparityMetrics m;
  ASSERT_TRUE(evaluateDisparity(r.disparity, r.gt, cv::Mat(), 1.0, &m).ok());
  EXPECT_EQ(m.evaluated, 9);  // pixel 8 has unknown ground truth
  EXPECT_EQ(m.valid, 8);      // pixel 7 is NaN
  // gt 100: 104 good (4 <= 5 % of 100), 106 bad (6 > 5), 105 good (5 is not > 5);
  // gt 20: 23.5 bad (3.5 > 3 and > 1), 22.9 good (2.9 <= 3), 17 good (3 is not > 3),
  // 16.5 bad (3.5, below gt); gt 200: 209 good (9 <= 10).
  EXPECT_EQ(m.d1_bad, 3);
  EXPECT_DOUBLE_EQ(m.d1_rate, 3.0 / 8.0);
  EXPECT_DOUBLE_EQ(m.d1_or_missing_rate, (3.0 + 1.0) / 9.0);
  // The > 1 px count of the same pixels, for contrast: every valid pixel's error exceeds 1.
  EXPECT_EQ(m.bad, 8);
  EXPECT_TRUE(isD1Bad(6.0, 100.0));
  EXPECT_FALSE(isD1Bad(4.0, 100.0));
  EXPECT_TRUE(isD1Bad(3.5, 20.0));
  EXPECT_FALSE(isD1Bad(2.9, 20.0));
}

TEST(DisparityMetricsTest, D1IsIndependentOfTheBadThreshold) {
  D1Row r;
  for (double threshold : {0.0, 1.0, 2.0, 4.0, 100.0}) {
    DisparityMetrics m;
    ASSERT_TRUE(evaluateDisparity(r.disparity, r.gt, cv::Mat(), threshold, &m).ok());
    EXPECT_EQ(m.d1_bad, 3) << threshold;
    EXPECT_DOUBLE_EQ(m.d1_rate, 3.0 / 8.0) << threshold;
    EXPECT_DOUBLE_EQ(m.d1_or_missing_rate, 4.0 / 9.0) << threshold;
  }
  // A mask restricts D1 like every other count: pixels 1 (bad), 2 (good), 7 (missing).
  const cv::Mat mask = (cv::Mat_<uchar>(1, 10) << 0, 255, 255, 0, 0, 0, 0, 255, 255, 0);
  DisparityMetrics m;
  ASSERT_TRUE(evaluateDisparity(r.disparity, r.gt, mask, 1.0, &m).ok());
  EXPECT_EQ(m.evaluated, 3);
  EXPECT_EQ(m.valid, 2);
  EXPECT_EQ(m.d1_bad, 1);
  EXPECT_DOUBLE_EQ(m.d1_rate, 1.0 / 2.0);
  EXPECT_DOUBLE_EQ(m.d1_or_missing_rate, 2.0 / 3.0);
}

TEST(DisparityMetricsTest, ThresholdChangesOnlyTheBadCount) {
  Row r;
  DisparityMetrics m;
  ASSERT_TRUE(evaluateDisparity(r.disparity, r.gt, cv::Mat(), 0.5, &m).ok());
  EXPECT_EQ(m.bad, 3);  // 1, 1.25, 3
  ASSERT_TRUE(evaluateDisparity(r.disparity, r.gt, cv::Mat(), 2.0, &m).ok());
  EXPECT_EQ(m.bad, 1);
  EXPECT_EQ(m.valid, 5);
}

TEST(DisparityMetricsTest, OnlyMaskValue255IsEvaluated) {
  Row r;
  // disc.png style: 255 evaluated, 128 another region, 0 not evaluated.
  const cv::Mat mask = (cv::Mat_<uchar>(1, 8) << 255, 128, 255, 255, 0, 255, 128, 255);
  DisparityMetrics m;
  ASSERT_TRUE(evaluateDisparity(r.disparity, r.gt, mask, 1.0, &m).ok());
  EXPECT_EQ(m.evaluated, 4);  // pixels 0, 2, 3, 5 (7 has unknown gt)
  EXPECT_EQ(m.valid, 3);
  EXPECT_EQ(m.bad, 1);
}

TEST(DisparityMetricsTest, EmptyRegionGivesZeroRates) {
  Row r;
  const cv::Mat mask = cv::Mat::zeros(1, 8, CV_8UC1);
  DisparityMetrics m;
  ASSERT_TRUE(evaluateDisparity(r.disparity, r.gt, mask, 1.0, &m).ok());
  EXPECT_EQ(m.evaluated, 0);
  EXPECT_EQ(m.density, 0.0);
  EXPECT_EQ(m.bad_rate, 0.0);
  EXPECT_EQ(m.d1_bad, 0);
  EXPECT_EQ(m.d1_rate, 0.0);
  EXPECT_EQ(m.d1_or_missing_rate, 0.0);
}

TEST(DisparityMetricsTest, RejectsBadInputWithAReason) {
  Row r;
  DisparityMetrics m;
  Status s = evaluateDisparity(cv::Mat(), r.gt, cv::Mat(), 1.0, &m);
  EXPECT_FALSE(s.ok());
  EXPECT_NE(s.message().find("disparity"), std::string::npos) << s.message();
  cv::Mat d16;
  r.disparity.convertTo(d16, CV_16S);
  EXPECT_FALSE(evaluateDisparity(d16, r.gt, cv::Mat(), 1.0, &m).ok());
  EXPECT_FALSE(evaluateDisparity(r.disparity, cv::Mat::zeros(1, 7, CV_32F), cv::Mat(), 1.0, &m).ok());
  EXPECT_FALSE(evaluateDisparity(r.disparity, r.gt, cv::Mat::zeros(2, 8, CV_8U), 1.0, &m).ok());
  EXPECT_FALSE(evaluateDisparity(r.disparity, r.gt, cv::Mat::zeros(1, 8, CV_16U), 1.0, &m).ok());
  EXPECT_FALSE(evaluateDisparity(r.disparity, r.gt, cv::Mat(), -1.0, &m).ok());
  EXPECT_FALSE(evaluateDisparity(r.disparity, r.gt, cv::Mat(), 1.0, nullptr).ok());
}

}  // namespace
}  // namespace embedded_stereo
