// Fill strategies on small constructed cases and against brute-force references.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "embedded_stereo/core/confidence/disparity_fill.h"

namespace embedded_stereo {
namespace {

const float kNaN = std::numeric_limits<float>::quiet_NaN();

// A one-row disparity from values (NaN = not measured).
void makeRow(const std::vector<float>& values, cv::Mat* disparity, cv::Mat* measured) {
  const int cols = static_cast<int>(values.size());
  disparity->create(1, cols, CV_32FC1);
  measured->create(1, cols, CV_8UC1);
  for (int x = 0; x < cols; ++x) {
    disparity->at<float>(0, x) = values[x];
    measured->at<uint8_t>(0, x) = std::isfinite(values[x]) ? 1 : 0;
  }
}

std::vector<float> rowOf(const cv::Mat& m) {
  std::vector<float> v;
  for (int x = 0; x < m.cols; ++x) v.push_back(m.at<float>(0, x));
  return v;
}

void expectRow(const std::vector<float>& actual, const std::vector<float>& expected) {
  ASSERT_EQ(actual.size(), expected.size());
  for (size_t i = 0; i < actual.size(); ++i) {
    if (std::isnan(expected[i])) {
      EXPECT_TRUE(std::isnan(actual[i])) << "x=" << i;
    } else {
      EXPECT_FLOAT_EQ(actual[i], expected[i]) << "x=" << i;
    }
  }
}

int fillRow(FillStrategy strategy, const std::vector<float>& in, std::vector<float>* out,
            cv::Mat* filled) {
  cv::Mat disparity, measured;
  makeRow(in, &disparity, &measured);
  DisparityFill fill;
  const int n = fill.apply(strategy, 3, measured, &disparity, filled);
  *out = rowOf(disparity);
  return n;
}

TEST(DisparityFill, InvalidateChangesNothing) {
  std::vector<float> out;
  cv::Mat filled;
  EXPECT_EQ(fillRow(FillStrategy::kInvalidate, {1, kNaN, 3}, &out, &filled), 0);
  expectRow(out, {1, kNaN, 3});
  EXPECT_EQ(cv::countNonZero(filled), 0);
}

TEST(DisparityFill, PreviousUsesTheLastMeasuredPixelOnTheScanline) {
  std::vector<float> out;
  cv::Mat filled;
  EXPECT_EQ(fillRow(FillStrategy::kPrevious, {kNaN, kNaN, 5, kNaN, kNaN, 2, kNaN}, &out, &filled), 5);
  expectRow(out, {5, 5, 5, 5, 5, 2, 2});
  EXPECT_EQ(filled.at<uint8_t>(0, 0), 255);
  EXPECT_EQ(filled.at<uint8_t>(0, 2), 0);
  EXPECT_EQ(fillRow(FillStrategy::kPrevious, {kNaN, kNaN}, &out, &filled), 0);
  expectRow(out, {kNaN, kNaN});
}

TEST(DisparityFill, BackgroundTakesTheSmallerBoundingDisparity) {
  std::vector<float> out;
  cv::Mat filled;
  EXPECT_EQ(fillRow(FillStrategy::kBackground, {kNaN, 4, kNaN, kNaN, 9, kNaN, 2.5f, kNaN},
                    &out, &filled), 5);
  expectRow(out, {4, 4, 4, 4, 9, 2.5f, 2.5f, 2.5f});
}

TEST(DisparityFill, WeightedIsANormalisedConvolution) {
  std::vector<float> out;
  cv::Mat filled;
  // Window 3: a gap pixel between 2 and 4 gets their mean; one at the edge of reach of
  // only one measured pixel takes it; pixels two or more away from every measured one stay.
  EXPECT_EQ(fillRow(FillStrategy::kWeighted, {2, kNaN, 4, kNaN, kNaN, kNaN, 7}, &out, &filled), 3);
  expectRow(out, {2, 3, 4, 4, kNaN, 7, 7});
}

TEST(DisparityFill, NearestDiagonalFollowsTheDiagonalRays) {
  // 5x5, measured: (0,0)=1 and (4,1)=8 (x, y). Pixel (2,2) sees (0,0) at 2 steps up-left.
  cv::Mat disparity(5, 5, CV_32FC1, cv::Scalar(kNaN));
  cv::Mat measured(5, 5, CV_8UC1, cv::Scalar(0));
  disparity.at<float>(0, 0) = 1;
  measured.at<uint8_t>(0, 0) = 1;
  disparity.at<float>(1, 4) = 8;
  measured.at<uint8_t>(1, 4) = 1;
  DisparityFill fill;
  cv::Mat filled;
  fill.apply(FillStrategy::kNearestDiagonal, 3, measured, &disparity, &filled);
  EXPECT_FLOAT_EQ(disparity.at<float>(2, 2), 1.0f);  // (0,0) 2 steps; (4,1) not on a diagonal
  EXPECT_FLOAT_EQ(disparity.at<float>(2, 3), 8.0f);  // (4,1) 1 step up-right
  EXPECT_FLOAT_EQ(disparity.at<float>(1, 1), 1.0f);
  EXPECT_FLOAT_EQ(disparity.at<float>(3, 2), 8.0f);  // (x=3? no) y=3,x=2: (4,1) 2 steps up-right
  EXPECT_TRUE(std::isnan(disparity.at<float>(0, 1)));  // (1,0): no diagonal reaches a source
  EXPECT_EQ(filled.at<uint8_t>(0, 1), 0);
  // Tie at 2 steps between (0,0)=1 and (4,... ): (2,2) vs (4,0)? add (4,0)=0.5 -> smaller wins.
  disparity.at<float>(0, 4) = 0.5f;
  measured.at<uint8_t>(0, 4) = 1;
  fill.apply(FillStrategy::kNearestDiagonal, 3, measured, &disparity, &filled);
  EXPECT_FLOAT_EQ(disparity.at<float>(2, 2), 0.5f);
}

// Random masks: the filled values against brute-force references.
class RandomFill : public ::testing::TestWithParam<int> {
 protected:
  void SetUp() override {
    std::mt19937 rng(GetParam());
    rows_ = 7 + GetParam() % 13;
    cols_ = 5 + (GetParam() * 7) % 17;
    const int percent = 3 + (GetParam() * 11) % 60;
    disparity_.create(rows_, cols_, CV_32FC1);
    measured_.create(rows_, cols_, CV_8UC1);
    for (int y = 0; y < rows_; ++y) {
      for (int x = 0; x < cols_; ++x) {
        const bool m = static_cast<int>(rng() % 100) < percent;
        measured_.at<uint8_t>(y, x) = m;
        // Value encodes the position so a fill result names its source.
        disparity_.at<float>(y, x) = m ? static_cast<float>(y * cols_ + x) : kNaN;
      }
    }
  }
  int rows_ = 0, cols_ = 0;
  cv::Mat disparity_, measured_;
};

TEST_P(RandomFill, NearestIsTheEuclideanNearestMeasuredPixel) {
  cv::Mat out = disparity_.clone(), filled;
  DisparityFill fill;
  const int n = fill.apply(FillStrategy::kNearest, 3, measured_, &out, &filled);
  const bool any = cv::countNonZero(measured_) > 0;
  EXPECT_EQ(n, any ? rows_ * cols_ - cv::countNonZero(measured_) : 0);
  for (int y = 0; y < rows_; ++y) {
    for (int x = 0; x < cols_; ++x) {
      if (measured_.at<uint8_t>(y, x)) {
        ASSERT_EQ(out.at<float>(y, x), disparity_.at<float>(y, x));
        continue;
      }
      int best = std::numeric_limits<int>::max();
      for (int v = 0; v < rows_; ++v) {
        for (int u = 0; u < cols_; ++u) {
          if (measured_.at<uint8_t>(v, u)) best = std::min(best, (u - x) * (u - x) + (v - y) * (v - y));
        }
      }
      if (!any) {
        ASSERT_TRUE(std::isnan(out.at<float>(y, x)));
        continue;
      }
      const int source = static_cast<int>(out.at<float>(y, x));
      const int sy = source / cols_, sx = source % cols_;
      ASSERT_TRUE(measured_.at<uint8_t>(sy, sx));
      ASSERT_EQ((sx - x) * (sx - x) + (sy - y) * (sy - y), best) << x << "," << y;
      ASSERT_EQ(filled.at<uint8_t>(y, x), 255);
    }
  }
}

TEST_P(RandomFill, NearestDiagonalMatchesARaySearch) {
  cv::Mat out = disparity_.clone(), filled;
  DisparityFill fill;
  fill.apply(FillStrategy::kNearestDiagonal, 3, measured_, &out, &filled);
  for (int y = 0; y < rows_; ++y) {
    for (int x = 0; x < cols_; ++x) {
      if (measured_.at<uint8_t>(y, x)) continue;
      int best_steps = std::numeric_limits<int>::max();
      float best_value = kNaN;
      for (int dy : {-1, 1}) {
        for (int dx : {-1, 1}) {
          for (int s = 1;; ++s) {
            const int u = x + s * dx, v = y + s * dy;
            if (u < 0 || v < 0 || u >= cols_ || v >= rows_) break;
            if (!measured_.at<uint8_t>(v, u)) continue;
            const float value = disparity_.at<float>(v, u);
            if (s < best_steps || (s == best_steps && value < best_value)) {
              best_steps = s;
              best_value = value;
            }
            break;
          }
        }
      }
      if (std::isnan(best_value)) {
        ASSERT_TRUE(std::isnan(out.at<float>(y, x)));
        ASSERT_EQ(filled.at<uint8_t>(y, x), 0);
      } else {
        ASSERT_EQ(out.at<float>(y, x), best_value) << x << "," << y;
        ASSERT_EQ(filled.at<uint8_t>(y, x), 255);
      }
    }
  }
}

TEST_P(RandomFill, WeightedMatchesADirectSum) {
  for (int window : {3, 7}) {
    cv::Mat out = disparity_.clone(), filled;
    DisparityFill fill;
    fill.apply(FillStrategy::kWeighted, window, measured_, &out, &filled);
    const int r = window / 2;
    const double sigma = std::max(0.5, r / 2.0);
    for (int y = 0; y < rows_; ++y) {
      for (int x = 0; x < cols_; ++x) {
        if (measured_.at<uint8_t>(y, x)) continue;
        double sum = 0, weight = 0;
        for (int v = std::max(0, y - r); v <= std::min(rows_ - 1, y + r); ++v) {
          for (int u = std::max(0, x - r); u <= std::min(cols_ - 1, x + r); ++u) {
            if (!measured_.at<uint8_t>(v, u)) continue;
            const double w = std::exp(-((u - x) * (u - x) + (v - y) * (v - y)) / (2 * sigma * sigma));
            sum += w * disparity_.at<float>(v, u);
            weight += w;
          }
        }
        if (weight == 0) {
          ASSERT_TRUE(std::isnan(out.at<float>(y, x)));
        } else {
          ASSERT_NEAR(out.at<float>(y, x), sum / weight, 1e-3 * (1 + sum / weight));
        }
      }
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Seeds, RandomFill, ::testing::Range(0, 12));

}  // namespace
}  // namespace embedded_stereo
