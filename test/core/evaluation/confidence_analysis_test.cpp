// Confidence detection totals (thesis Table 6-2), sparsification curves and error profiles on
// constructed maps with known answers.
#include <cmath>

#include <gtest/gtest.h>

#include "embedded_stereo/core/evaluation/confidence_analysis.h"

namespace embedded_stereo {
namespace {

// Ten pixels, gt 5; errors 0 0 0 0 0 0 1 2 3 4 (the last four are bad).
struct Map {
  cv::Mat disparity{1, 10, CV_32FC1, cv::Scalar(5.0f)};
  cv::Mat gt{1, 10, CV_32FC1, cv::Scalar(5.0f)};
  Map() {
    for (int i = 0; i < 4; ++i) disparity.at<float>(0, 6 + i) = 5.0f + (i + 1);
  }
};

TEST(ConfidenceDetection, SplitsMarkedPixelsIntoFalseAndDetectedErrors) {
  Map m;
  cv::Mat low = cv::Mat::zeros(1, 10, CV_8UC1);
  low.at<uchar>(0, 0) = 255;  // a good pixel: false error
  low.at<uchar>(0, 7) = 255;  // error 2
  low.at<uchar>(0, 9) = 1;    // error 4 (any non-zero marks)
  ConfidenceDetection d;
  ASSERT_TRUE(analyseConfidenceDetection(m.disparity, low, m.gt, cv::Mat(), &d).ok());
  EXPECT_EQ(d.evaluated, 10);
  EXPECT_EQ(d.marked, 3);
  EXPECT_EQ(d.false_errors, 1);
  EXPECT_EQ(d.detected.count, 2);
  EXPECT_EQ(d.detected.sum, 32 + 64);
  EXPECT_EQ(d.detected.sum_squares, 32 * 32 + 64 * 64);
  EXPECT_EQ(d.missed.count, 2);
  EXPECT_EQ(d.missed.sum, 16 + 48);
  EXPECT_FALSE(analyseConfidenceDetection(m.disparity, cv::Mat(1, 10, CV_32FC1), m.gt, cv::Mat(), &d).ok());
}

TEST(Sparsification, PerfectConfidenceMatchesTheOracle) {
  Map m;
  cv::Mat confidence(1, 10, CV_32FC1);
  for (int x = 0; x < 10; ++x) confidence.at<float>(0, x) = 10.0f - x;  // errors increase
  SparsificationCurve c;
  ASSERT_TRUE(computeSparsificationCurve(m.disparity, confidence, m.gt, cv::Mat(), 0.5, 10, &c).ok());
  ASSERT_EQ(c.density.size(), 10u);
  EXPECT_DOUBLE_EQ(c.density.back(), 1.0);
  EXPECT_DOUBLE_EQ(c.error_rate[5], 0.0);        // 6 best pixels are exact
  EXPECT_DOUBLE_EQ(c.error_rate[6], 1.0 / 7.0);
  EXPECT_DOUBLE_EQ(c.error_rate.back(), 0.4);
  EXPECT_NEAR(c.area, c.oracle_area, 1e-12);
  // Reversed confidence is the worst order: a larger area, same end point.
  SparsificationCurve worst;
  cv::Mat reversed = -confidence;
  ASSERT_TRUE(computeSparsificationCurve(m.disparity, reversed, m.gt, cv::Mat(), 0.5, 10, &worst).ok());
  EXPECT_DOUBLE_EQ(worst.error_rate[0], 1.0);
  EXPECT_DOUBLE_EQ(worst.error_rate.back(), 0.4);
  EXPECT_GT(worst.area, c.area + 0.3);
}

TEST(Sparsification, TiedConfidenceGivesTheExpectedRate) {
  Map m;
  cv::Mat confidence(1, 10, CV_32FC1, cv::Scalar(1.0f));
  SparsificationCurve c;
  ASSERT_TRUE(computeSparsificationCurve(m.disparity, confidence, m.gt, cv::Mat(), 0.5, 5, &c).ok());
  for (double r : c.error_rate) EXPECT_NEAR(r, 0.4, 1e-12);
  EXPECT_NEAR(c.area, 0.4, 1e-12);
}

TEST(Sparsification, MissingPixelsLowerTheLastDensity) {
  Map m;
  m.disparity.at<float>(0, 0) = std::nanf("");
  cv::Mat confidence(1, 10, CV_32FC1, cv::Scalar(1.0f));
  confidence.at<float>(0, 1) = std::nanf("");  // not output either
  SparsificationCurve c;
  ASSERT_TRUE(computeSparsificationCurve(m.disparity, confidence, m.gt, cv::Mat(), 0.5, 4, &c).ok());
  EXPECT_DOUBLE_EQ(c.density.back(), 0.8);
  EXPECT_NEAR(c.error_rate.back(), 0.5, 1e-12);
}

TEST(ErrorProfile, EqualCountBinsInValueOrder) {
  Map m;
  cv::Mat value(1, 10, CV_32FC1);
  for (int x = 0; x < 10; ++x) value.at<float>(0, x) = static_cast<float>(x);
  std::vector<ErrorProfileBin> p;
  ASSERT_TRUE(computeErrorProfile(m.disparity, value, m.gt, cv::Mat(), 2, &p).ok());
  ASSERT_EQ(p.size(), 2u);
  EXPECT_EQ(p[0].pixels, 5);
  EXPECT_DOUBLE_EQ(p[0].mean_abs_error, 0.0);
  EXPECT_DOUBLE_EQ(p[1].mean_abs_error, (1 + 2 + 3 + 4) / 5.0);
  EXPECT_DOUBLE_EQ(p[1].bad_rate, 0.8);
  EXPECT_DOUBLE_EQ(p[1].value_low, 5.0);
  EXPECT_DOUBLE_EQ(p[1].value_high, 9.0);
}

}  // namespace
}  // namespace embedded_stereo
