// The filter against a plain per-pixel reimplementation of the documented rules, on random
// evidence of odd widths (vectorised loops and their tails), with one and several threads.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <random>

#include "embedded_stereo/core/confidence_filter.h"

namespace embedded_stereo {
namespace {

MatchingEvidence randomEvidence(int rows, int cols, unsigned seed) {
  std::mt19937 rng(seed);
  MatchingEvidence e;
  e.create(rows, cols);
  e.window_size = 5;
  e.small_window_disparity.create(rows, cols, CV_16SC1);
  e.texture.create(rows, cols, CV_32FC1);
  for (int y = 0; y < rows; ++y) {
    for (int x = 0; x < cols; ++x) {
      const int d = static_cast<int>(rng() % 9) - 2;
      e.best_disparity.at<int16_t>(y, x) = d;
      e.disparity.at<int16_t>(y, x) = d * kSubpixelScale + static_cast<int>(rng() % 16) - 8;
      e.best_cost.at<Cost>(y, x) = rng() % 600;
      e.second_cost.at<Cost>(y, x) =
          rng() % 7 == 0 ? kMaxCost : e.best_cost.at<Cost>(y, x) + rng() % 150;
      e.second_disparity.at<int16_t>(y, x) =
          rng() % 7 == 0 ? kInvalidDisparity16 : d + 2 + rng() % 5;
      e.right_disparity.at<int16_t>(y, x) =
          rng() % 11 == 0 ? kInvalidDisparity16 : static_cast<int>(rng() % 9) - 2;
      e.small_window_disparity.at<int16_t>(y, x) =
          rng() % 13 == 0 ? kInvalidDisparity16 : d + static_cast<int>(rng() % 5) - 2;
      e.texture.at<float>(y, x) = rng() % 17 == 0 ? NAN : static_cast<float>(rng() % 40);
      if (rng() % 9 == 0) {
        e.disparity.at<int16_t>(y, x) = kInvalidDisparity16;
        e.best_disparity.at<int16_t>(y, x) = kInvalidDisparity16;
      }
    }
  }
  return e;
}

// The documented rules, one pixel at a time. Fills pass[] in check order and returns the
// product of scores.
float reference(const MatchingEvidence& e, const ConfidenceOptions& o, int x, int y, bool pass[6]) {
  const int d = e.best_disparity.at<int16_t>(y, x);
  const Cost best = e.best_cost.at<Cost>(y, x), second = e.second_cost.at<Cost>(y, x);
  const int d2 = e.second_disparity.at<int16_t>(y, x);
  float q = 1.0f;
  const double area = e.window_size * e.window_size;
  pass[0] = best >= std::ceil(o.cost_low * area - 1e-6) && best <= std::floor(o.cost_high * area + 1e-6);
  q *= (o.cost_high * area - best) / ((o.cost_high - o.cost_low) * area);
  const float v = e.texture.at<float>(y, x);
  pass[1] = v >= o.texture_threshold * o.texture_threshold;
  q *= v / (v + o.texture_threshold * o.texture_threshold);
  pass[2] = second == kMaxCost || static_cast<float>(second) >= static_cast<float>(best) * static_cast<float>(1 + o.uniqueness_ratio);
  if (second != kMaxCost) q *= second > 0 ? 1.0f - static_cast<float>(best) / second : 0.0f;
  pass[3] = d2 == kInvalidDisparity16 || std::abs(d2 - d) <= o.second_best_max_distance;
  if (d2 != kInvalidDisparity16) q *= 1.0f - std::abs(d2 - d) / (o.second_best_max_distance + 1.0f);
  const int ds = e.small_window_disparity.at<int16_t>(y, x);
  pass[4] = ds != kInvalidDisparity16 && std::abs(ds - d) <= o.multi_window_max_diff;
  q *= 1.0f - std::abs(ds - d) / (o.multi_window_max_diff + 1.0f);
  const int xr = x - d;
  const bool lr_ok = xr >= 0 && xr < e.best_disparity.cols &&
                     e.right_disparity.at<int16_t>(y, xr) != kInvalidDisparity16;
  const int offset = lr_ok ? e.right_disparity.at<int16_t>(y, xr) - d : 1000;
  pass[5] = lr_ok && std::abs(offset) <= o.left_right_max_diff;
  q *= 1.0f - std::abs(offset) / (o.left_right_max_diff + 1.0f);
  return q;
}

class ConfidenceReference : public ::testing::TestWithParam<int> {};

TEST_P(ConfidenceReference, MatchesThePerPixelRules) {
  const int cols = 17 + GetParam() * 13, rows = 9 + GetParam() * 3;
  const MatchingEvidence e = randomEvidence(rows, cols, 100 + GetParam());
  ConfidenceOptions o;
  o.cost_threshold_check = o.texture_check = o.second_best_check = o.multi_window_check = true;
  o.cost_low = 2;
  o.cost_high = 20;
  o.texture_threshold = 3;
  o.left_right_max_diff = 2;
  o.second_best_max_distance = 4;
  o.multi_window_max_diff = 1;
  o.min_confidence = GetParam() % 2 == 0 ? 0.0 : 0.02;
  ConfidenceFilter filter;
  ASSERT_TRUE(filter.setOptions(o).ok());
  for (int threads : {1, 2}) {
    cv::setNumThreads(threads);
    cv::Mat disparity, confidence;
    ConfidenceStatistics stats;
    ASSERT_TRUE(filter.apply(e, &disparity, &confidence, &stats).ok());
    cv::setNumThreads(-1);
    int expected_failed[6] = {0, 0, 0, 0, 0, 0};
    int expected_matched = 0, expected_valid = 0, expected_below = 0;
    for (int y = 0; y < rows; ++y) {
      for (int x = 0; x < cols; ++x) {
        const bool matched = e.disparity.at<int16_t>(y, x) != kInvalidDisparity16 &&
                             e.best_disparity.at<int16_t>(y, x) != kInvalidDisparity16;
        float expected_c = 0.0f;
        if (matched) {
          ++expected_matched;
          bool pass[6];
          const float q = reference(e, o, x, y, pass);
          bool all = true;
          for (int i = 0; i < 6; ++i) {
            expected_failed[i] += !pass[i];
            all = all && pass[i];
          }
          if (all) {
            expected_c = kMinMeasuredConfidence + (1 - kMinMeasuredConfidence) * q;
            if (expected_c < o.min_confidence) {
              ++expected_below;
              expected_c = 0.0f;
            }
          }
        }
        const float c = confidence.at<float>(y, x);
        ASSERT_NEAR(c, expected_c, 1e-5) << x << "," << y << " threads " << threads;
        ASSERT_EQ(c > 0, std::isfinite(disparity.at<float>(y, x)));
        if (c > 0) {
          ++expected_valid;
          ASSERT_EQ(disparity.at<float>(y, x),
                    e.disparity.at<int16_t>(y, x) / static_cast<float>(kSubpixelScale));
        }
      }
    }
    EXPECT_EQ(stats.matched, expected_matched);
    EXPECT_EQ(stats.valid, expected_valid);
    ASSERT_EQ(stats.rejected.size(), o.min_confidence > 0 ? 7u : 6u);
    for (int i = 0; i < 6; ++i) EXPECT_EQ(stats.rejected[i].second, expected_failed[i]) << stats.rejected[i].first;
    if (o.min_confidence > 0) {
      EXPECT_EQ(stats.rejected[6].second, expected_below);
    }
    EXPECT_GT(expected_valid, 0);
  }
}

INSTANTIATE_TEST_SUITE_P(Sizes, ConfidenceReference, ::testing::Range(0, 6));

}  // namespace
}  // namespace embedded_stereo
