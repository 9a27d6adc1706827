// Thesis Count / Sum / Sum of Squares and the per-region evaluation on constructed maps.
#include <cmath>

#include <gtest/gtest.h>

#include "embedded_stereo/core/evaluation/region_evaluation.h"
#include "embedded_stereo/core/evaluation/thesis_error_totals.h"

namespace embedded_stereo {
namespace {

const float kNan = std::nanf("");

// One row: ground truth 10 everywhere except an unknown pixel; errors 0, 0.5, 1, 2, 3.25,
// missing, (unknown gt), 0.
struct Row {
  cv::Mat disparity = cv::Mat(1, 8, CV_32FC1);
  cv::Mat gt{1, 8, CV_32FC1, cv::Scalar(10.0f)};
  Row() {
    const float d[8] = {10.0f, 10.5f, 11.0f, 8.0f, 13.25f, kNan, 3.0f, 10.0f};
    for (int x = 0; x < 8; ++x) disparity.at<float>(0, x) = d[x];
    gt.at<float>(0, 6) = 0.0f;
  }
};

TEST(ThesisErrorTotals, CountsErrorsOfOnePixelOrMoreInSixteenths) {
  Row r;
  ThesisErrorTotals t;
  ASSERT_TRUE(computeThesisErrorTotals(r.disparity, r.gt, cv::Mat(), &t).ok());
  EXPECT_EQ(t.evaluated, 7);
  EXPECT_EQ(t.missing, 1);
  EXPECT_EQ(t.count, 3);                          // 1, 2 and 3.25 px
  EXPECT_EQ(t.sum, 16 + 32 + 52);                 // sixteenths
  EXPECT_EQ(t.sum_squares, 256 + 1024 + 52 * 52);
}

TEST(ThesisErrorTotals, MaskSelectsPixels) {
  Row r;
  cv::Mat mask = cv::Mat::zeros(1, 8, CV_8UC1);
  mask.at<uchar>(0, 3) = 255;
  mask.at<uchar>(0, 4) = 128;  // disc.png's "elsewhere" is not evaluated
  ThesisErrorTotals t;
  ASSERT_TRUE(computeThesisErrorTotals(r.disparity, r.gt, mask, &t).ok());
  EXPECT_EQ(t.evaluated, 1);
  EXPECT_EQ(t.count, 1);
  EXPECT_EQ(t.sum, 32);
}

TEST(ThesisErrorTotals, RejectsMismatchedInput) {
  Row r;
  ThesisErrorTotals t;
  EXPECT_FALSE(computeThesisErrorTotals(r.disparity, cv::Mat(2, 8, CV_32FC1), cv::Mat(), &t).ok());
  EXPECT_FALSE(computeThesisErrorTotals(cv::Mat(1, 8, CV_16SC1), r.gt, cv::Mat(), &t).ok());
  EXPECT_FALSE(computeThesisErrorTotals(r.disparity, r.gt, cv::Mat(1, 8, CV_32FC1), &t).ok());
  EXPECT_FALSE(computeThesisErrorTotals(r.disparity, r.gt, cv::Mat(), nullptr).ok());
}

TEST(RegionEvaluation, MiddleburyRatesAtEachThreshold) {
  Row r;
  RegionEvaluation e;
  ASSERT_TRUE(evaluateRegion(r.disparity, r.gt, cv::Mat(), &e).ok());
  // 7 evaluated, 6 valid; errors 0, .5, 1, 2, 3.25, 0.
  EXPECT_EQ(e.at(0.5).bad, 3);  // > 0.5: 1, 2, 3.25
  EXPECT_EQ(e.at(1.0).bad, 2);
  EXPECT_EQ(e.at(2.0).bad, 1);
  EXPECT_NEAR(e.at(1.0).bad_or_missing_rate, 3.0 / 7.0, 1e-12);
  EXPECT_NEAR(e.density(), 6.0 / 7.0, 1e-12);
  EXPECT_NEAR(e.meanAbsError(), (0.5 + 1 + 2 + 3.25) / 6.0, 1e-9);
  EXPECT_EQ(e.thesis.count, 3);
}

}  // namespace
}  // namespace embedded_stereo
