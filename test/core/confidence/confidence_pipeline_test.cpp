// The filter on evidence from the real SadMatcher: a random texture shifted by a known
// disparity, with a flat (textureless) patch and an occluding strip.
#include <gtest/gtest.h>

#include <cmath>

#include "embedded_stereo/core/confidence_filter.h"
#include "embedded_stereo/core/sad_matcher.h"
#include "../../support/test_data.h"

namespace embedded_stereo {
namespace {

constexpr int kShift = 6;

// left(x) = right(x - kShift): every pixel with a candidate has true disparity kShift.
void makePair(cv::Mat* left, cv::Mat* right) {
  *right = testing_support::randomImage(60, 90, CV_8UC1, 11).clone();
  *left = cv::Mat(right->size(), CV_8UC1, cv::Scalar(0));
  (*right)(cv::Rect(0, 0, right->cols - kShift, right->rows))
      .copyTo((*left)(cv::Rect(kShift, 0, right->cols - kShift, right->rows)));
  // A flat patch, the same in both views.
  left->colRange(40, 60).rowRange(20, 40).setTo(128);
  right->colRange(40 - kShift, 60 - kShift).rowRange(20, 40).setTo(128);
}

MatchingEvidence match(const cv::Mat& left, const cv::Mat& right, const EvidenceRequest& request) {
  MatcherOptions options;
  options.window_size = 7;
  options.disparity_range = 16;
  SadMatcher matcher;
  EXPECT_TRUE(matcher.setOptions(options).ok());
  matcher.setRequest(request);
  MatchingEvidence evidence;
  const Status s = matcher.compute(left, right, &evidence);
  EXPECT_TRUE(s.ok()) << s.message();
  return evidence;
}

TEST(ConfidencePipeline, DefaultsKeepTheTrueDisparity) {
  cv::Mat left, right;
  makePair(&left, &right);
  ConfidenceFilter filter;
  const MatchingEvidence evidence = match(left, right, filter.evidenceRequest());
  cv::Mat disparity, confidence;
  ConfidenceStatistics stats;
  ASSERT_TRUE(filter.apply(evidence, &disparity, &confidence, &stats).ok());
  int textured = 0, textured_valid = 0;
  for (int y = 3; y < left.rows - 3; ++y) {
    for (int x = kShift + 3; x < left.cols - 3; ++x) {
      const float d = disparity.at<float>(y, x);
      // Pixels with some support (confidence above the floor) are right.
      if (std::isfinite(d) && confidence.at<float>(y, x) > kMinMeasuredConfidence) {
        EXPECT_NEAR(d, kShift, 0.5) << x << "," << y;
      }
      const bool near_flat = x >= 40 - 3 && x < 60 + 3 && y >= 20 - 3 && y < 40 + 3;
      if (!near_flat) {
        ++textured;
        textured_valid += std::isfinite(d);
      }
    }
  }
  EXPECT_GT(textured_valid, 0.97 * textured);
  // Inside the flat patch every disparity ties at cost 0: uniqueness (second >= best * 1.15)
  // cannot reject 0 == 0, but the score is 0, so the confidence is the floor.
  for (int y = 24; y < 36; ++y) {
    for (int x = 44; x < 56; ++x) {
      const float c = confidence.at<float>(y, x);
      EXPECT_TRUE(c == 0.0f || c == kMinMeasuredConfidence) << x << "," << y << " " << c;
    }
  }
  // Textured pixels are confident.
  EXPECT_GT(confidence.at<float>(10, 20), 0.5f);
}

TEST(ConfidencePipeline, TextureCheckRejectsTheFlatPatchAndFillCoversIt) {
  cv::Mat left, right;
  makePair(&left, &right);
  ConfidenceOptions options;
  options.uniqueness_check = false;
  options.texture_check = true;
  options.texture_threshold = 4.0;
  options.fill = FillStrategy::kNearest;
  ConfidenceFilter filter;
  ASSERT_TRUE(filter.setOptions(options).ok());
  const MatchingEvidence evidence = match(left, right, filter.evidenceRequest());
  ASSERT_FALSE(evidence.texture.empty());
  cv::Mat disparity, confidence;
  ConfidenceStatistics stats;
  ASSERT_TRUE(filter.apply(evidence, &disparity, &confidence, &stats).ok());
  int texture_rejected = -1;
  for (const auto& entry : stats.rejected) {
    if (entry.first == "texture") texture_rejected = entry.second;
  }
  EXPECT_GE(texture_rejected, 14 * 14);  // the patch minus its window border
  for (int y = 24; y < 36; ++y) {
    for (int x = 44; x < 56; ++x) {
      EXPECT_TRUE(filter.filledMask().at<uint8_t>(y, x)) << x << "," << y;
      EXPECT_EQ(confidence.at<float>(y, x), kFilledConfidence);
      EXPECT_NEAR(disparity.at<float>(y, x), kShift, 0.5);  // filled from the textured rim
    }
  }
  EXPECT_EQ(stats.valid, stats.pixels);
}

}  // namespace
}  // namespace embedded_stereo
