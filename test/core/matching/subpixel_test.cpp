// Subpixel refinement: exact integer rounding, and accuracy on a synthetic slanted plane.
#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>

#include "embedded_stereo/core/sad_matcher.h"
#include "embedded_stereo/core/subpixel.h"

namespace embedded_stereo {
namespace {

// Exact rational rounding (ties away from zero), the definition refineSubpixel implements.
int exactOffset(int64_t num, int64_t den) {
  const int64_t q = num >= 0 ? (2 * num + den) / (2 * den) : -((-2 * num + den) / (2 * den));
  return static_cast<int>(std::clamp<int64_t>(q, -kSubpixelScale / 2, kSubpixelScale / 2));
}

TEST(Subpixel, MatchesExactIntegerRounding) {
  cv::RNG rng(3);
  for (int i = 0; i < 200000; ++i) {
    const int range = i % 3 == 0 ? 60 : (i % 3 == 1 ? 60000 : 30000000);
    const Cost c0 = rng.uniform(0, range);
    const Cost cm = c0 + rng.uniform(0, range);
    const Cost cp = c0 + rng.uniform(0, range);
    const int d = rng.uniform(-100, 100);
    for (Subpixel m : {Subpixel::kEquiangular, Subpixel::kParabola}) {
      const int64_t den = m == Subpixel::kEquiangular ? 2 * std::max<int64_t>(cm - c0, cp - c0)
                                                      : 2 * (int64_t(cm) - 2 * int64_t(c0) + cp);
      const int expected = den <= 0 ? d * kSubpixelScale
                                    : d * kSubpixelScale + exactOffset((int64_t(cm) - cp) * kSubpixelScale, den);
      ASSERT_EQ(refineSubpixel(d, cm, c0, cp, m), expected) << cm << " " << c0 << " " << cp;
    }
  }
}

TEST(Subpixel, HandlesMissingNeighboursAndTies) {
  EXPECT_EQ(refineSubpixel(5, kMaxCost, 10, 20, Subpixel::kEquiangular), 5 * kSubpixelScale);
  EXPECT_EQ(refineSubpixel(5, 20, 10, kMaxCost, Subpixel::kParabola), 5 * kSubpixelScale);
  EXPECT_EQ(refineSubpixel(5, 10, 10, 10, Subpixel::kParabola), 5 * kSubpixelScale);
  EXPECT_EQ(refineSubpixel(5, 30, 10, 30, Subpixel::kEquiangular), 5 * kSubpixelScale);
  EXPECT_EQ(refineSubpixel(5, 30, 10, 20, Subpixel::kOff), 5 * kSubpixelScale);
  // Equiangular: (30 - 20) / (2 * 20) = 0.25 px = 4/16 toward d - 1... sign: c_minus > c_plus
  // means the minimum lies toward d + 1.
  EXPECT_EQ(refineSubpixel(5, 30, 10, 20, Subpixel::kEquiangular), 5 * kSubpixelScale + 4);
}

// A fronto-slanted plane: disparity d(x) = a + b x varies continuously, rendered from a smooth
// texture with linear interpolation, so integer matching leaves up to 0.5 px error and subpixel
// refinement must remove most of it.
TEST(Subpixel, ReducesErrorOnASlantedPlane) {
  const int W = 320, H = 120;
  cv::Mat texture(H, 2 * W, CV_32F);
  cv::RNG rng(11);
  rng.fill(texture, cv::RNG::UNIFORM, 0, 255);
  cv::GaussianBlur(texture, texture, cv::Size(0, 0), 1.2);
  cv::Mat left(H, W, CV_8U), right(H, W, CV_8U), truth(H, W, CV_32F);
  auto sample = [&](int y, double u) {
    const int i = static_cast<int>(std::floor(u));
    const double f = u - i;
    return texture.at<float>(y, i) * (1 - f) + texture.at<float>(y, i + 1) * f;
  };
  const double a = 10.0, b = 0.03;  // d from 10 to ~19.6 px
  for (int y = 0; y < H; ++y) {
    for (int x = 0; x < W; ++x) {
      left.at<uint8_t>(y, x) = cv::saturate_cast<uint8_t>(sample(y, x + 40));
      truth.at<float>(y, x) = static_cast<float>(a + b * x);
    }
    // Right pixel x_r sees the surface point whose left column x satisfies x - d(x) = x_r.
    for (int xr = 0; xr < W; ++xr) {
      const double x = (xr + a) / (1 - b);
      right.at<uint8_t>(y, xr) = cv::saturate_cast<uint8_t>(sample(y, x + 40));
    }
  }
  auto meanError = [&](Subpixel mode) {
    MatcherOptions o;
    o.window_size = 9;
    o.disparity_range = 32;
    o.subpixel = mode;
    SadMatcher m;
    EXPECT_TRUE(m.setOptions(o).ok());
    MatchingEvidence e;
    EXPECT_TRUE(m.compute(left, right, &e).ok());
    cv::Mat d;
    e.toFloatDisparity(&d);
    double sum = 0;
    int n = 0;
    for (int y = 10; y < H - 10; ++y) {
      for (int x = 60; x < W - 10; ++x) {
        if (!isValidDisparity(d.at<float>(y, x))) continue;
        sum += std::abs(d.at<float>(y, x) - truth.at<float>(y, x));
        ++n;
      }
    }
    EXPECT_GT(n, (H - 20) * (W - 70) * 0.95);
    return sum / n;
  };
  const double integer = meanError(Subpixel::kOff);
  const double equiangular = meanError(Subpixel::kEquiangular);
  const double parabola = meanError(Subpixel::kParabola);
  std::printf("slanted plane mean |error|: integer %.3f px, equiangular %.3f px, parabola %.3f px\n",
              integer, equiangular, parabola);
  EXPECT_GT(integer, 0.2);  // the test scene really needs subpixel
  EXPECT_LT(equiangular, 0.12);
  EXPECT_LT(parabola, 0.15);
  EXPECT_LT(equiangular, integer / 2);
}

}  // namespace
}  // namespace embedded_stereo
