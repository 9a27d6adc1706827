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
