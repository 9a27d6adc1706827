// Continuous confidence scores computed from hand-made evidence with known answers.
#include <cmath>

#include <gtest/gtest.h>

#include "embedded_stereo/core/evaluation/confidence_scores.h"

namespace embedded_stereo {
namespace {

// One row of 8 pixels: best disparity 2 everywhere except pixel 0 (unmatched); costs 49 per
// pixel of a 7x7 window; second best 4 pixels away at cost 98; the right view agrees except
// at right column 3 (disparity 5 there, so left pixel 5 has offset 3).
MatchingEvidence makeEvidence() {
  MatchingEvidence e;
  e.create(1, 8);
  e.window_size = 7;
  e.best_disparity.setTo(2);
  e.best_disparity.at<int16_t>(0, 0) = kInvalidDisparity16;
  e.disparity = e.best_disparity * kSubpixelScale;
  e.best_cost.setTo(49);
  e.second_disparity.setTo(6);
  e.second_cost.setTo(98);
  e.second_cost.at<int32_t>(0, 7) = kMaxCost;  // no rival
  e.right_disparity.setTo(2);
  e.right_disparity.at<int16_t>(0, 3) = 5;
  return e;
}

TEST(ConfidenceScores, ScoresFromTheEvidence) {
  const MatchingEvidence e = makeEvidence();
  cv::Mat s;
  ASSERT_TRUE(computeConfidenceScore(e, "cost", &s).ok());
  EXPECT_TRUE(std::isnan(s.at<float>(0, 0)));  // unmatched
  EXPECT_FLOAT_EQ(s.at<float>(0, 1), -1.0f);   // 49 / 49 grey levels per pixel
  ASSERT_TRUE(computeConfidenceScore(e, "uniqueness", &s).ok());
  EXPECT_FLOAT_EQ(s.at<float>(0, 1), 1.0f);    // (98 - 49) / 49
  EXPECT_GT(s.at<float>(0, 7), 1e30f);         // no rival: most unique
  ASSERT_TRUE(computeConfidenceScore(e, "second_best_distance", &s).ok());
  EXPECT_FLOAT_EQ(s.at<float>(0, 4), -4.0f);
  ASSERT_TRUE(computeConfidenceScore(e, "left_right", &s).ok());
  EXPECT_FLOAT_EQ(s.at<float>(0, 4), 0.0f);
  EXPECT_FLOAT_EQ(s.at<float>(0, 5), -3.0f);   // right column 3 says 5
  EXPECT_TRUE(std::isnan(s.at<float>(0, 1)));  // x - d = -1: outside the image
}

TEST(ConfidenceScores, MissingPlanesAndUnknownNamesAreErrors) {
  MatchingEvidence e = makeEvidence();
  cv::Mat s;
  EXPECT_FALSE(computeConfidenceScore(e, "multi_window", &s).ok());
  EXPECT_FALSE(computeConfidenceScore(e, "texture", &s).ok());
  EXPECT_FALSE(computeConfidenceScore(e, "psychic", &s).ok());
  e.small_window_disparity = cv::Mat(1, 8, CV_16SC1, cv::Scalar(3));
  ASSERT_TRUE(computeConfidenceScore(e, "multi_window", &s).ok());
  EXPECT_FLOAT_EQ(s.at<float>(0, 2), -1.0f);
}

}  // namespace
}  // namespace embedded_stereo
