// ConfidenceFilter: checks combined in order, statistics, confidence encoding, errors.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "embedded_stereo/core/confidence/confidence_methods.h"
#include "embedded_stereo/core/confidence_filter.h"
#include "evidence_builder.h"

namespace embedded_stereo {
namespace {

using testing_support::countFinite;
using testing_support::setUnmatched;
using testing_support::uniformEvidence;

int rejectedBy(const ConfidenceStatistics& s, const std::string& name) {
  for (const auto& entry : s.rejected) {
    if (entry.first == name) return entry.second;
  }
  ADD_FAILURE() << "no statistics entry " << name;
  return -1;
}

ConfidenceOptions allOff() { return noMethods(ConfidenceOptions{}); }

TEST(ConfidenceFilter, OutputIsTheFixedPointDisparityInPixels) {
  MatchingEvidence e = uniformEvidence(2, 4, 2);
  e.disparity.setTo(2 * kSubpixelScale + 5);  // 2.3125 px
  setUnmatched(&e, 3, 1);
  ConfidenceFilter filter;
  ASSERT_TRUE(filter.setOptions(allOff()).ok());
  cv::Mat disparity, confidence;
  ConfidenceStatistics stats;
  ASSERT_TRUE(filter.apply(e, &disparity, &confidence, &stats).ok());
  ASSERT_EQ(disparity.type(), CV_32FC1);
  EXPECT_FLOAT_EQ(disparity.at<float>(0, 0), 2.3125f);
  EXPECT_TRUE(std::isnan(disparity.at<float>(1, 3)));
  EXPECT_FLOAT_EQ(confidence.at<float>(0, 0), 1.0f);  // no check: full confidence
  EXPECT_EQ(confidence.at<float>(1, 3), 0.0f);
  EXPECT_EQ(stats.pixels, 8);
  EXPECT_EQ(stats.matched, 7);
  EXPECT_EQ(stats.valid, 7);
  EXPECT_EQ(stats.measured, 7);
  EXPECT_EQ(stats.filled, 0);
  EXPECT_TRUE(stats.rejected.empty());
}

TEST(ConfidenceFilter, DefaultChecksRejectAndCountEveryFailure) {
  MatchingEvidence e = uniformEvidence(1, 8, 2);
  e.second_cost.at<Cost>(0, 1) = 101;  // x = 1 fails uniqueness and left-right (x - d < 0)
  e.second_cost.at<Cost>(0, 5) = 101;  // x = 5 fails uniqueness only
  ConfidenceFilter filter;  // defaults: left-right (1 px) and uniqueness (15 %)
  cv::Mat disparity, confidence;
  ConfidenceStatistics stats;
  ASSERT_TRUE(filter.apply(e, &disparity, &confidence, &stats).ok());
  ASSERT_EQ(stats.rejected.size(), 2u);
  EXPECT_EQ(stats.rejected[0].first, "uniqueness");
  EXPECT_EQ(stats.rejected[1].first, "left_right");
  EXPECT_EQ(rejectedBy(stats, "uniqueness"), 2);
  EXPECT_EQ(rejectedBy(stats, "left_right"), 2);
  EXPECT_EQ(stats.valid, 5);
  for (int x : {0, 1, 5}) EXPECT_TRUE(std::isnan(disparity.at<float>(0, x))) << x;
  EXPECT_FLOAT_EQ(disparity.at<float>(0, 2), 2.0f);
  // Kept pixels: uniqueness score 1 - 100 / 1000, left-right offset 0 -> score 1.
  const float expected = kMinMeasuredConfidence + (1 - kMinMeasuredConfidence) * 0.9f;
  EXPECT_NEAR(confidence.at<float>(0, 2), expected, 1e-6);
  // The left-right offset plane.
  const cv::Mat& offset = filter.leftRightOffset();
  ASSERT_EQ(offset.size(), e.size());
  EXPECT_EQ(offset.at<int16_t>(0, 0), kInvalidDisparity16);
  EXPECT_EQ(offset.at<int16_t>(0, 4), 0);
}

TEST(ConfidenceFilter, MinConfidenceDropsWeakPixels) {
  MatchingEvidence e = uniformEvidence(1, 4, 0);
  const Cost second[4] = {1000, 200, 125, kMaxCost};  // uniqueness scores 0.9, 0.5, 0.2, 1
  for (int x = 0; x < 4; ++x) e.second_cost.at<Cost>(0, x) = second[x];
  ConfidenceOptions o = allOff();
  o.uniqueness_check = true;
  o.min_confidence = 0.6;
  ConfidenceFilter filter;
  ASSERT_TRUE(filter.setOptions(o).ok());
  cv::Mat disparity, confidence;
  ConfidenceStatistics stats;
  ASSERT_TRUE(filter.apply(e, &disparity, &confidence, &stats).ok());
  EXPECT_EQ(rejectedBy(stats, "uniqueness"), 0);
  EXPECT_EQ(rejectedBy(stats, "min_confidence"), 2);
  EXPECT_TRUE(std::isfinite(disparity.at<float>(0, 0)));
  EXPECT_TRUE(std::isnan(disparity.at<float>(0, 1)));
  EXPECT_TRUE(std::isnan(disparity.at<float>(0, 2)));
  EXPECT_FLOAT_EQ(confidence.at<float>(0, 3), 1.0f);
  for (int x = 0; x < 4; ++x) {
    const float c = confidence.at<float>(0, x);
    EXPECT_EQ(c == 0.0f, std::isnan(disparity.at<float>(0, x))) << x;
    if (c > 0) {
      EXPECT_GE(c, o.min_confidence);
    }
  }
}

TEST(ConfidenceFilter, FilledPixelsAreMarked) {
  MatchingEvidence e = uniformEvidence(3, 6, 1);
  e.right_disparity.setTo(1);
  e.right_disparity.at<int16_t>(1, 2) = 4;  // left x = 3 of row 1 fails left-right
  ConfidenceOptions o = allOff();
  o.left_right_check = true;
  o.fill = FillStrategy::kNearest;
  ConfidenceFilter filter;
  ASSERT_TRUE(filter.setOptions(o).ok());
  cv::Mat disparity, confidence;
  ConfidenceStatistics stats;
  ASSERT_TRUE(filter.apply(e, &disparity, &confidence, &stats).ok());
  // Column 0 (x - d outside) and pixel (3, 1) are rejected, then filled with disparity 1.
  EXPECT_EQ(rejectedBy(stats, "left_right"), 4);
  EXPECT_EQ(stats.filled, 4);
  EXPECT_EQ(stats.valid, 18);
  EXPECT_EQ(stats.measured, 14);
  EXPECT_EQ(countFinite(disparity), 18);
  const cv::Mat& filled = filter.filledMask();
  ASSERT_EQ(filled.size(), e.size());
  for (int y = 0; y < 3; ++y) {
    for (int x = 0; x < 6; ++x) {
      const bool expect_filled = x == 0 || (x == 3 && y == 1);
      const float c = confidence.at<float>(y, x);
      EXPECT_EQ(filled.at<uint8_t>(y, x) != 0, expect_filled) << x << "," << y;
      EXPECT_EQ(isFilledConfidence(c), expect_filled) << x << "," << y;
      EXPECT_EQ(isMeasuredConfidence(c), !expect_filled) << x << "," << y;
      EXPECT_FLOAT_EQ(disparity.at<float>(y, x), 1.0f);
    }
  }
  EXPECT_EQ(confidence.at<float>(1, 3), kFilledConfidence);
}

TEST(ConfidenceFilter, SpeckleRunsAfterTheChecks) {
  MatchingEvidence e = uniformEvidence(5, 5, 3);
  e.disparity.at<int16_t>(2, 2) = 9 * kSubpixelScale;  // a one-pixel island
  ConfidenceOptions o = allOff();
  o.speckle_check = true;
  o.speckle_size = 1;
  o.speckle_range = 1.0;
  ConfidenceFilter filter;
  ASSERT_TRUE(filter.setOptions(o).ok());
  cv::Mat disparity, confidence;
  ConfidenceStatistics stats;
  ASSERT_TRUE(filter.apply(e, &disparity, &confidence, &stats).ok());
  EXPECT_EQ(rejectedBy(stats, "speckle"), 1);
  EXPECT_TRUE(std::isnan(disparity.at<float>(2, 2)));
  EXPECT_EQ(confidence.at<float>(2, 2), 0.0f);
  EXPECT_EQ(stats.valid, 24);
}

TEST(ConfidenceFilter, EvidenceRequestFollowsTheEnabledChecks) {
  ConfidenceFilter filter;
  EXPECT_FALSE(filter.evidenceRequest().small_window);
  EXPECT_FALSE(filter.evidenceRequest().texture);
  ConfidenceOptions o;
  o.multi_window_check = true;
  ASSERT_TRUE(filter.setOptions(o).ok());
  EXPECT_TRUE(filter.evidenceRequest().small_window);
  EXPECT_FALSE(filter.evidenceRequest().texture);
  o.texture_check = true;
  ASSERT_TRUE(filter.setOptions(o).ok());
  EXPECT_TRUE(filter.evidenceRequest().texture);
}

TEST(ConfidenceFilter, MissingOptionalPlaneIsAnError) {
  ConfidenceOptions o;
  o.texture_check = true;
  ConfidenceFilter filter;
  ASSERT_TRUE(filter.setOptions(o).ok());
  MatchingEvidence e = uniformEvidence(4, 4, 1);
  cv::Mat disparity, confidence;
  ConfidenceStatistics stats;
  const Status s = filter.apply(e, &disparity, &confidence, &stats);
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.message().find("texture"), std::string::npos) << s.message();
}

TEST(ConfidenceFilter, BadInputIsAnError) {
  ConfidenceFilter filter;
  cv::Mat disparity, confidence;
  ConfidenceStatistics stats;
  MatchingEvidence empty;
  EXPECT_FALSE(filter.apply(empty, &disparity, &confidence, &stats).ok());
  MatchingEvidence e = uniformEvidence(4, 4, 1);
  EXPECT_FALSE(filter.apply(e, nullptr, &confidence, &stats).ok());
  e.right_disparity.create(3, 4, CV_16SC1);
  EXPECT_FALSE(filter.apply(e, &disparity, &confidence, &stats).ok());
}

TEST(ConfidenceFilter, BadOptionsKeepThePreviousOnes) {
  ConfidenceFilter filter;
  ConfidenceOptions o;
  o.uniqueness_ratio = 0.3;
  ASSERT_TRUE(filter.setOptions(o).ok());
  o.uniqueness_ratio = -1;
  const Status s = filter.setOptions(o);
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.message().find("uniqueness_ratio"), std::string::npos);
  EXPECT_EQ(filter.options().uniqueness_ratio, 0.3);
}

TEST(ConfidenceFilter, BuffersAreReusedAndCopiesAreIndependent) {
  MatchingEvidence e = uniformEvidence(16, 16, 2);
  ConfidenceFilter filter;
  cv::Mat disparity, confidence;
  ConfidenceStatistics stats;
  ASSERT_TRUE(filter.apply(e, &disparity, &confidence, &stats).ok());
  const uchar* d0 = disparity.data;
  const uchar* c0 = confidence.data;
  ASSERT_TRUE(filter.apply(e, &disparity, &confidence, &stats).ok());
  EXPECT_EQ(disparity.data, d0);
  EXPECT_EQ(confidence.data, c0);
  ConfidenceFilter copy = filter;
  cv::Mat d2, c2;
  ASSERT_TRUE(copy.apply(e, &d2, &c2, &stats).ok());
  EXPECT_NE(copy.leftRightOffset().data, filter.leftRightOffset().data);
  EXPECT_EQ(cv::norm(confidence, c2, cv::NORM_INF), 0.0);
}

// Random evidence through every method at once: confidence in [0, 1], exactly 0 where the
// disparity is invalid; with a fill, exactly kFilledConfidence where filled.
TEST(ConfidenceFilter, ConfidenceEncodingOnRandomEvidence) {
  std::mt19937 rng(7);
  const int rows = 23, cols = 37;
  MatchingEvidence e;
  e.create(rows, cols);
  e.window_size = 5;
  e.small_window_disparity.create(rows, cols, CV_16SC1);
  e.texture.create(rows, cols, CV_32FC1);
  for (int y = 0; y < rows; ++y) {
    for (int x = 0; x < cols; ++x) {
      // Blocks of constant disparity so that consistent regions exist.
      const int d = ((x / 6) + (y / 5)) % 4;
      e.best_disparity.at<int16_t>(y, x) = d;
      e.disparity.at<int16_t>(y, x) = d * kSubpixelScale + static_cast<int>(rng() % 16) - 8;
      e.best_cost.at<Cost>(y, x) = 50 + rng() % 500;
      e.second_cost.at<Cost>(y, x) = e.best_cost.at<Cost>(y, x) + 20 + rng() % 200;
      e.second_disparity.at<int16_t>(y, x) = d + 2 + rng() % 4;
      e.right_disparity.at<int16_t>(y, x) = d + (rng() % 8 == 0 ? 3 : 0);
      e.small_window_disparity.at<int16_t>(y, x) = d + (rng() % 6 == 0 ? 2 : 0);
      e.texture.at<float>(y, x) = static_cast<float>(rng() % 100);
      if (rng() % 10 == 0) setUnmatched(&e, x, y);
    }
  }
  ConfidenceOptions o;
  o.cost_threshold_check = o.multi_window_check = o.second_best_check = true;
  o.texture_check = o.speckle_check = true;
  o.cost_low = 3;
  o.cost_high = 18;
  o.left_right_max_diff = 3;
  o.second_best_max_distance = 4;
  o.speckle_size = 3;
  o.speckle_range = 1;
  o.min_confidence = 0.05;
  for (const char* fill : {"invalidate", "previous", "nearest", "nearest_diagonal", "weighted",
                           "background"}) {
    ASSERT_TRUE(parseFillStrategy(fill, &o.fill).ok());
    ConfidenceFilter filter;
    ASSERT_TRUE(filter.setOptions(o).ok());
    cv::Mat disparity, confidence;
    ConfidenceStatistics stats;
    ASSERT_TRUE(filter.apply(e, &disparity, &confidence, &stats).ok()) << fill;
    int filled = 0, valid = 0;
    for (int y = 0; y < rows; ++y) {
      for (int x = 0; x < cols; ++x) {
        const float c = confidence.at<float>(y, x);
        const bool is_filled = filter.filledMask().at<uint8_t>(y, x) != 0;
        ASSERT_GE(c, 0.0f);
        ASSERT_LE(c, 1.0f);
        ASSERT_EQ(c == 0.0f, std::isnan(disparity.at<float>(y, x))) << fill << " " << x << "," << y;
        ASSERT_EQ(is_filled, c == kFilledConfidence) << fill;
        if (!is_filled && c > 0) {
          ASSERT_GE(c, o.min_confidence);
        }
        filled += is_filled;
        valid += c > 0;
      }
    }
    EXPECT_EQ(stats.filled, filled) << fill;
    EXPECT_EQ(stats.valid, valid) << fill;
    EXPECT_EQ(stats.rejected.size(), 8u);
    EXPECT_GT(stats.measured, 0) << fill;
    for (const auto& entry : stats.rejected) EXPECT_GT(entry.second, 0) << fill << " " << entry.first;
    if (o.fill != FillStrategy::kInvalidate) {
      EXPECT_GT(filled, 0) << fill;
    }
  }
}

}  // namespace
}  // namespace embedded_stereo
