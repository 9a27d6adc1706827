// Each per-pixel confidence check on hand-made evidence with a known answer.
#include <gtest/gtest.h>

#include "embedded_stereo/core/confidence/confidence_checks.h"
#include "evidence_builder.h"

namespace embedded_stereo {
namespace {

using testing_support::setUnmatched;
using testing_support::uniformEvidence;

// Runs one check over the whole image: keep (CV_8U, 1 = kept) and score (CV_32F) planes,
// starting from "matched" = disparity valid and score 1. Returns the failure count.
int runCheck(const ConfidenceCheck& check, const MatchingEvidence& e, cv::Mat* keep,
             cv::Mat* score) {
  EXPECT_TRUE(check.checkEvidence(e).ok()) << check.checkEvidence(e).message();
  cv::Mat matched = e.best_disparity != kInvalidDisparity16;
  matched /= 255;
  matched.copyTo(*keep);
  score->create(e.size(), CV_32FC1);
  score->setTo(1.0f);
  int failed = 0;
  for (int y = 0; y < e.best_disparity.rows; ++y) {
    failed += check.evaluateRow(e, y, matched.ptr<uint8_t>(y), keep->ptr<uint8_t>(y),
                                score->ptr<float>(y));
  }
  return failed;
}

TEST(LeftRightCheck, AcceptsWithinMaxDiffAndReportsTheOffset) {
  MatchingEvidence e = uniformEvidence(1, 10, 2);
  // Right view at x_r = x - 2: offsets for x = 2..9 are right[x-2] - 2.
  const int16_t right[10] = {2, 3, 5, 0, 2, 2, kInvalidDisparity16, 2, 2, 2};
  for (int x = 0; x < 10; ++x) e.right_disparity.at<int16_t>(0, x) = right[x];
  LeftRightCheck check(1);
  cv::Mat offset(e.size(), CV_16SC1, cv::Scalar(99));
  check.setOffsetPlane(&offset);
  cv::Mat keep, score;
  const int failed = runCheck(check, e, &keep, &score);
  // x = 0, 1: x - d outside the image. x = 4: offset 3; x = 5: offset -2; x = 8: invalid right.
  const int expected_keep[10] = {0, 0, 1, 1, 0, 0, 1, 1, 0, 1};
  const int expected_offset[10] = {kInvalidDisparity16, kInvalidDisparity16, 0, 1, 3, -2, 0, 0,
                                   kInvalidDisparity16, 0};
  for (int x = 0; x < 10; ++x) {
    EXPECT_EQ(keep.at<uint8_t>(0, x), expected_keep[x]) << "x=" << x;
    EXPECT_EQ(offset.at<int16_t>(0, x), expected_offset[x]) << "x=" << x;
  }
  EXPECT_EQ(failed, 5);
  EXPECT_FLOAT_EQ(score.at<float>(0, 2), 1.0f);   // offset 0
  EXPECT_FLOAT_EQ(score.at<float>(0, 3), 0.5f);   // 1 - 1 / (1 + 1)
}

TEST(LeftRightCheck, NegativeDisparityLooksToTheRight) {
  MatchingEvidence e = uniformEvidence(1, 6, -2);
  LeftRightCheck check(0);
  cv::Mat keep, score;
  EXPECT_EQ(runCheck(check, e, &keep, &score), 2);  // x = 4, 5: x + 2 outside
  EXPECT_EQ(keep.at<uint8_t>(0, 3), 1);
  EXPECT_EQ(keep.at<uint8_t>(0, 4), 0);
}

TEST(UniquenessCheck, RejectsWhenSecondIsWithinTheRatio) {
  MatchingEvidence e = uniformEvidence(1, 5, 3);
  const Cost second[5] = {115, 114, 200, kMaxCost, 100};
  for (int x = 0; x < 5; ++x) e.second_cost.at<Cost>(0, x) = second[x];
  UniquenessCheck check(0.15);
  cv::Mat keep, score;
  EXPECT_EQ(runCheck(check, e, &keep, &score), 2);
  const int expected[5] = {1, 0, 1, 1, 0};
  for (int x = 0; x < 5; ++x) EXPECT_EQ(keep.at<uint8_t>(0, x), expected[x]) << "x=" << x;
  EXPECT_FLOAT_EQ(score.at<float>(0, 2), 0.5f);  // 1 - 100 / 200
  EXPECT_FLOAT_EQ(score.at<float>(0, 3), 1.0f);  // no second candidate: unique
}

TEST(UniquenessCheck, ZeroRatioAcceptsEqualCosts) {
  MatchingEvidence e = uniformEvidence(1, 2, 3);
  e.second_cost.setTo(100);
  e.best_cost.at<Cost>(0, 1) = 0;
  e.second_cost.at<Cost>(0, 1) = 0;
  UniquenessCheck check(0.0);
  cv::Mat keep, score;
  EXPECT_EQ(runCheck(check, e, &keep, &score), 0);
  EXPECT_FLOAT_EQ(score.at<float>(0, 0), 0.0f);
  EXPECT_FLOAT_EQ(score.at<float>(0, 1), 0.0f);
}

TEST(CostThresholdCheck, BoundsArePerWindowPixel) {
  MatchingEvidence e = uniformEvidence(1, 5, 1);
  e.window_size = 7;  // 49 pixels: thesis thresholds 128 and 750
  const Cost cost[5] = {127, 128, 439, 750, 751};
  for (int x = 0; x < 5; ++x) e.best_cost.at<Cost>(0, x) = cost[x];
  CostThresholdCheck check(128.0 / 49, 750.0 / 49);
  cv::Mat keep, score;
  EXPECT_EQ(runCheck(check, e, &keep, &score), 2);
  const int expected[5] = {0, 1, 1, 1, 0};
  for (int x = 0; x < 5; ++x) EXPECT_EQ(keep.at<uint8_t>(0, x), expected[x]) << "x=" << x;
  EXPECT_NEAR(score.at<float>(0, 1), 1.0f, 1e-5);
  EXPECT_NEAR(score.at<float>(0, 2), 0.5f, 1e-5);
  EXPECT_NEAR(score.at<float>(0, 3), 0.0f, 1e-5);
}

TEST(CostThresholdCheck, NeedsTheWindowSize) {
  MatchingEvidence e = uniformEvidence(2, 2, 1);
  e.window_size = 0;
  EXPECT_FALSE(CostThresholdCheck(0, 10).checkEvidence(e).ok());
}

TEST(SecondBestCheck, RejectsFarSecondBest) {
  MatchingEvidence e = uniformEvidence(1, 4, 10);
  const int16_t second[4] = {12, 8, 13, kInvalidDisparity16};
  for (int x = 0; x < 4; ++x) e.second_disparity.at<int16_t>(0, x) = second[x];
  SecondBestCheck check(2);
  cv::Mat keep, score;
  EXPECT_EQ(runCheck(check, e, &keep, &score), 1);
  const int expected[4] = {1, 1, 0, 1};
  for (int x = 0; x < 4; ++x) EXPECT_EQ(keep.at<uint8_t>(0, x), expected[x]) << "x=" << x;
  EXPECT_FLOAT_EQ(score.at<float>(0, 0), 1.0f / 3.0f);
  EXPECT_FLOAT_EQ(score.at<float>(0, 3), 1.0f);
}

TEST(MultiWindowCheck, ComparesWithTheSmallWindow) {
  MatchingEvidence e = uniformEvidence(1, 4, 6);
  e.small_window_disparity.create(e.size(), CV_16SC1);
  const int16_t small[4] = {6, 7, 4, kInvalidDisparity16};
  for (int x = 0; x < 4; ++x) e.small_window_disparity.at<int16_t>(0, x) = small[x];
  MultiWindowCheck check(1);
  EvidenceRequest request;
  check.addRequest(&request);
  EXPECT_TRUE(request.small_window);
  cv::Mat keep, score;
  EXPECT_EQ(runCheck(check, e, &keep, &score), 2);
  const int expected[4] = {1, 1, 0, 0};
  for (int x = 0; x < 4; ++x) EXPECT_EQ(keep.at<uint8_t>(0, x), expected[x]) << "x=" << x;
  EXPECT_FLOAT_EQ(score.at<float>(0, 1), 0.5f);
}

TEST(MultiWindowCheck, MissingPlaneIsAnError) {
  MatchingEvidence e = uniformEvidence(2, 2, 1);
  const Status s = MultiWindowCheck(1).checkEvidence(e);
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.message().find("small_window_disparity"), std::string::npos) << s.message();
}

TEST(TextureCheck, ThresholdIsAStandardDeviation) {
  MatchingEvidence e = uniformEvidence(1, 4, 1);
  e.texture.create(e.size(), CV_32FC1);
  const float variance[4] = {3.99f, 4.0f, 12.0f, std::nanf("")};
  for (int x = 0; x < 4; ++x) e.texture.at<float>(0, x) = variance[x];
  TextureCheck check(2.0);  // grey levels: variance >= 4
  cv::Mat keep, score;
  EXPECT_EQ(runCheck(check, e, &keep, &score), 2);
  const int expected[4] = {0, 1, 1, 0};
  for (int x = 0; x < 4; ++x) EXPECT_EQ(keep.at<uint8_t>(0, x), expected[x]) << "x=" << x;
  EXPECT_FLOAT_EQ(score.at<float>(0, 1), 0.5f);
  EXPECT_FLOAT_EQ(score.at<float>(0, 2), 0.75f);
}

TEST(TextureCheck, WrongPlaneTypeIsAnError) {
  MatchingEvidence e = uniformEvidence(2, 2, 1);
  e.texture.create(e.size(), CV_16SC1);
  EXPECT_FALSE(TextureCheck(1.0).checkEvidence(e).ok());
  e.texture.create(3, 2, CV_32FC1);
  EXPECT_FALSE(TextureCheck(1.0).checkEvidence(e).ok());
}

TEST(ConfidenceChecks, UnmatchedPixelsAreNotCounted) {
  MatchingEvidence e = uniformEvidence(1, 3, 0);
  setUnmatched(&e, 1, 0);
  e.second_cost.setTo(100);  // every matched pixel fails uniqueness
  cv::Mat keep, score;
  EXPECT_EQ(runCheck(UniquenessCheck(0.5), e, &keep, &score), 2);
  EXPECT_EQ(keep.at<uint8_t>(0, 1), 0);
}

TEST(ConfidenceChecks, FactoryBuildsEnabledChecksInFixedOrder) {
  ConfidenceOptions o;
  o.left_right_check = o.uniqueness_check = o.cost_threshold_check = true;
  o.multi_window_check = o.second_best_check = o.texture_check = true;
  const auto checks = makeConfidenceChecks(o);
  const std::vector<std::string> expected = {"cost_threshold", "texture",      "uniqueness",
                                             "second_best",    "multi_window", "left_right"};
  ASSERT_EQ(checks.size(), expected.size());
  for (size_t i = 0; i < checks.size(); ++i) EXPECT_EQ(checks[i]->name(), expected[i]);
  o.left_right_check = o.uniqueness_check = o.cost_threshold_check = false;
  o.multi_window_check = o.second_best_check = o.texture_check = false;
  EXPECT_TRUE(makeConfidenceChecks(o).empty());
}

}  // namespace
}  // namespace embedded_stereo
