// CostVolumeMatcher (census and SAD costs, window and semi-global aggregation) against its
// brute-force reference, bit for bit, over the parameter space; and what the census cost is for.
#include <gtest/gtest.h>

#include <random>

#include <opencv2/imgproc.hpp>

#include "embedded_stereo/core/cost_volume_matcher.h"
#include "embedded_stereo/core/sad_matcher.h"
#include "../../support/test_data.h"
#include "../../support/evidence_checks.h"

namespace embedded_stereo {
namespace {

using testing_support::randomImage;

// A smooth random scene (blurred noise) and its right view shifted by `shift` pixels plus noise.
void makePair(int rows, int cols, int type, int shift, unsigned seed, cv::Mat* left, cv::Mat* right) {
  cv::Mat noise = randomImage(rows, cols, CV_8UC1, seed);
  cv::Mat smooth;
  cv::GaussianBlur(noise, smooth, cv::Size(3, 3), 0.8);
  cv::Mat l8 = smooth, r8(rows, cols, CV_8UC1);
  cv::Mat jitter = randomImage(rows, cols, CV_8UC1, seed + 1);
  for (int y = 0; y < rows; ++y) {
    for (int x = 0; x < cols; ++x) {
      const int sx = std::min(std::max(x + shift, 0), cols - 1);
      r8.at<uint8_t>(y, x) = cv::saturate_cast<uint8_t>(l8.at<uint8_t>(y, sx) + jitter.at<uint8_t>(y, x) % 7 - 3);
    }
  }
  if (type == CV_8UC1) {
    *left = l8;
    *right = r8;
  } else {
    l8.convertTo(*left, CV_16U, 257.0);
    r8.convertTo(*right, CV_16U, 257.0);
    // Low bits that an 8-bit shift drops but the 16-bit census sees.
    cv::Mat low = randomImage(rows, cols, CV_16UC1, seed + 2);
    for (int y = 0; y < rows; ++y) {
      for (int x = 0; x < cols; ++x) right->at<uint16_t>(y, x) ^= low.at<uint16_t>(y, x) & 0x7F;
    }
  }
}

using testing_support::expectSameEvidence;

std::string describe(const MatcherOptions& o, const cv::Mat& image, bool view) {
  return std::to_string(image.cols) + "x" + std::to_string(image.rows) +
         (image.depth() == CV_16U ? " mono16" : " mono8") + (view ? " (a view)" : "") + " cost " +
         toString(o.cost) + " census " + std::to_string(o.census_width) + "x" +
         std::to_string(o.census_height) + " window " + std::to_string(o.window_size) + " " +
         toString(o.aggregation) + " P1 " + std::to_string(o.sgm_p1) + " P2 " + std::to_string(o.sgm_p2) +
         " gradient " + std::to_string(o.sgm_p2_gradient) + " dmin " + std::to_string(o.min_disparity) +
         " range " + std::to_string(o.disparity_range) + " prefilter " + toString(o.prefilter) +
         " subpixel " + toString(o.subpixel) + " threads " + std::to_string(o.threads);
}

// One case with every SIMD kernel this CPU has, against the reference.
void expectMatchesReference(const cv::Mat& left, const cv::Mat& right, const MatcherOptions& o, bool view) {
  const std::string what = describe(o, left, view);
  ASSERT_TRUE(validate(o).ok()) << validate(o).message() << " for " << what;
  MatchingEvidence ref;
  ASSERT_TRUE(computeReferenceCostVolumeEvidence(left, right, o, &ref).ok()) << what;
  for (const std::string& simd : SadMatcher::availableSimd()) {
    ASSERT_TRUE(SadMatcher::forceSimd(simd).ok());
    CostVolumeMatcher matcher;
    ASSERT_TRUE(matcher.setOptions(o).ok()) << what;
    MatchingEvidence got;
    const Status s = matcher.compute(left, right, &got);
    ASSERT_TRUE(s.ok()) << s.message() << " for " << what;
    expectSameEvidence(got, ref, what + " simd " + simd);
  }
  ASSERT_TRUE(SadMatcher::forceSimd("").ok());
}

// Random options of the cost-volume matcher that fit 16-bit costs.
MatcherOptions randomOptions(std::mt19937* rng) {
  auto pick = [rng](int n) { return static_cast<int>((*rng)() % n); };
  MatcherOptions o;
  const MatchingCost costs[] = {MatchingCost::kSad, MatchingCost::kCensus, MatchingCost::kCensusSad};
  const Aggregation aggregations[] = {Aggregation::kWindow, Aggregation::kSgm4, Aggregation::kSgm8};
  const int census[][2] = {{3, 3}, {5, 5}, {7, 5}, {9, 7}, {7, 9}, {5, 3}};
  const Prefilter prefilters[] = {Prefilter::kNone, Prefilter::kSobelX, Prefilter::kLoG};
  do {
    o.cost = costs[pick(3)];
    o.aggregation = aggregations[pick(3)];
    const int* c = census[pick(6)];
    o.census_width = c[0];
    o.census_height = c[1];
    o.window_size = 1 + 2 * pick(3);
    o.min_disparity = pick(13) - 8;
    const int ranges[] = {1, 2, 5, 16, 17, 33};
    o.disparity_range = ranges[pick(6)];
    o.prefilter = prefilters[pick(3)];
    o.prefilter_cap = 1 + pick(63);
    o.sgm_p1 = pick(20);
    o.sgm_p2 = o.sgm_p1 + 1 + pick(300);
    o.sgm_p2_gradient = pick(2) ? 0 : 1 + pick(64);
    const Subpixel subpixel[] = {Subpixel::kOff, Subpixel::kEquiangular, Subpixel::kParabola};
    o.subpixel = subpixel[pick(3)];
    o.threads = 1 + pick(3);
  } while (!validate(o).ok());
  return o;
}

TEST(CostVolumeMatcher, EqualsReferenceOverRandomOptions) {
  std::mt19937 rng(20261217);
  for (int i = 0; i < 60; ++i) {
    const MatcherOptions o = randomOptions(&rng);
    const int rows = 17 + static_cast<int>(rng() % 20), cols = 23 + static_cast<int>(rng() % 40);
    const int type = rng() % 4 == 0 ? CV_16UC1 : CV_8UC1;
    cv::Mat left, right;
    makePair(rows + 4, cols + 6, type, 3 + static_cast<int>(rng() % 5), 100 + i, &left, &right);
    // Every third case on views with strides wider than their rows.
    const bool view = i % 3 == 0;
    const cv::Rect roi = view ? cv::Rect(3, 2, cols, rows) : cv::Rect(0, 0, cols + 6, rows + 4);
    expectMatchesReference(left(roi), right(roi), o, view);
    if (HasFatalFailure()) return;
  }
}

TEST(CostVolumeMatcher, EqualsReferenceForEveryCostAndAggregation) {
  cv::Mat left, right;
  makePair(31, 57, CV_8UC1, 6, 7, &left, &right);
  for (MatchingCost cost : {MatchingCost::kSad, MatchingCost::kCensus, MatchingCost::kCensusSad}) {
    for (Aggregation a : {Aggregation::kWindow, Aggregation::kSgm4, Aggregation::kSgm8}) {
      for (int threads : {1, 2}) {
        MatcherOptions o;
        o.cost = cost;
        o.aggregation = a;
        o.window_size = a == Aggregation::kWindow ? 5 : 3;
        o.census_width = 7, o.census_height = 5;
        o.min_disparity = -3;
        o.disparity_range = 21;
        o.sgm_p1 = 10, o.sgm_p2 = 120, o.sgm_p2_gradient = 24;
        o.prefilter_cap = 15;
        o.threads = threads;
        expectMatchesReference(left, right, o, false);
      }
    }
  }
}

TEST(CostVolumeMatcher, EqualsReferenceAtTheLimits) {
  // The largest census window, 16-bit input, a range wider than the image, a single disparity.
  cv::Mat left, right;
  makePair(25, 40, CV_16UC1, 2, 11, &left, &right);
  MatcherOptions o;
  o.cost = MatchingCost::kCensus;
  o.aggregation = Aggregation::kSgm8;
  o.window_size = 1;
  o.census_width = 9, o.census_height = 7;
  o.min_disparity = -20;
  o.disparity_range = 61;
  o.sgm_p1 = 0, o.sgm_p2 = 8191 - 62;
  expectMatchesReference(left, right, o, false);
  o.disparity_range = 1;
  o.min_disparity = 2;
  expectMatchesReference(left, right, o, false);
  o.census_width = 7, o.census_height = 9;
  o.aggregation = Aggregation::kWindow;
  o.window_size = 3;
  o.disparity_range = 40;
  o.min_disparity = 0;
  expectMatchesReference(left, right, o, false);
}

// Ranges of whole pixel vectors (16 lanes baseline, 32 AVX2): no padding lanes, so the
// winner-take-all's unrolled spans (2, 4 and 8 vectors: the presets' 128) and the cost rows
// without padding run; images wider than the range.
TEST(CostVolumeMatcher, EqualsReferenceWithRangesOfWholeVectors) {
  cv::Mat left, right;
  makePair(21, 170, CV_8UC1, 11, 17, &left, &right);
  for (int range : {32, 64, 128}) {
    for (Aggregation a : {Aggregation::kWindow, Aggregation::kSgm4, Aggregation::kSgm8}) {
      MatcherOptions o;
      o.cost = MatchingCost::kCensus;
      o.aggregation = a;
      o.window_size = a == Aggregation::kWindow ? 3 : 1;
      o.census_width = 5, o.census_height = 5;
      o.min_disparity = range == 64 ? -5 : 0;
      o.disparity_range = range;
      o.sgm_p1 = 6, o.sgm_p2 = 90, o.sgm_p2_gradient = 16;
      o.threads = range == 32 ? 2 : 1;
      expectMatchesReference(left, right, o, false);
      if (HasFatalFailure()) return;
    }
  }
}

// A frame whose buffers cannot be indexed, or would take more than kMaxCostVolumeMemory, is
// refused with the reason before anything that large is allocated; the matcher stays usable.
TEST(CostVolumeMatcher, RefusesFramesTooLargeForItsMemory) {
  MatcherOptions o;
  o.cost = MatchingCost::kCensus;
  o.census_width = 9, o.census_height = 7;
  o.aggregation = Aggregation::kWindow;
  o.window_size = 21;
  o.disparity_range = 1024;
  o.threads = 1;
  CostVolumeMatcher matcher;
  ASSERT_TRUE(matcher.setOptions(o).ok());
  MatchingEvidence e;
  // 21 + 3 rows of 45000 x 1024 uint16 costs: one block over 2^31 bytes (it would wrap as int).
  const cv::Mat wide(27, 45000, CV_8UC1, cv::Scalar(0));
  Status s = matcher.compute(wide, wide, &e);
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.message().find("MiB of cost-volume memory"), std::string::npos) << s.message();
  // Eight paths store a whole volume: 2100 x 1000 x 1024 x 2 bytes is over 4 GiB.
  o.aggregation = Aggregation::kSgm8;
  o.window_size = 1;
  ASSERT_TRUE(matcher.setOptions(o).ok());
  const cv::Mat big(1000, 2100, CV_8UC1, cv::Scalar(0));
  s = matcher.compute(big, big, &e);
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.message().find("4096 MiB"), std::string::npos) << s.message();
  // The same matcher then matches a frame that fits, exactly.
  cv::Mat left, right;
  makePair(30, 60, CV_8UC1, 5, 8, &left, &right);
  o.disparity_range = 16;
  ASSERT_TRUE(matcher.setOptions(o).ok());
  ASSERT_TRUE(matcher.compute(left, right, &e).ok());
  MatchingEvidence ref;
  ASSERT_TRUE(computeReferenceCostVolumeEvidence(left, right, o, &ref).ok());
  expectSameEvidence(e, ref, "after the refusals");
}

TEST(CostVolumeMatcher, RepeatedCallsReuseBuffersAndStayExact) {
  cv::Mat l1, r1, l2, r2;
  makePair(30, 50, CV_8UC1, 4, 3, &l1, &r1);
  makePair(30, 50, CV_8UC1, 7, 4, &l2, &r2);
  MatcherOptions o;
  o.cost = MatchingCost::kCensus;
  o.aggregation = Aggregation::kSgm4;
  o.window_size = 1;
  o.disparity_range = 16;
  o.threads = 1;
  CostVolumeMatcher matcher;
  ASSERT_TRUE(matcher.setOptions(o).ok());
  const cv::Mat* lefts[] = {&l1, &l2, &l1};
  const cv::Mat* rights[] = {&r1, &r2, &r1};
  MatchingEvidence got, ref;
  for (int i = 0; i < 3; ++i) {
    ASSERT_TRUE(matcher.compute(*lefts[i], *rights[i], &got).ok());
    ASSERT_TRUE(computeReferenceCostVolumeEvidence(*lefts[i], *rights[i], o, &ref).ok());
    expectSameEvidence(got, ref, "call " + std::to_string(i));
  }
}

TEST(CostVolumeMatcher, CensusCodesFollowTheirDefinition) {
  // 3x3 census of a known patch: bit k set where neighbour k (raster order, centre skipped) is
  // darker than the centre; 0 where the window leaves the image.
  cv::Mat grey = (cv::Mat_<uint8_t>(3, 4) << 10, 50, 20, 0,
                                             60, 30, 30, 0,
                                             40, 20, 90, 0);
  cv::Mat codes;
  computeCensusCodes(grey, 3, 3, &codes);
  // Centre (1,1) = 30: neighbours 10 50 20 | 60 _ 30 | 40 20 90 -> darker: 10, 20, 20.
  EXPECT_EQ(codes.ptr<uint64_t>(1)[1], (1u << 0) | (1u << 2) | (1u << 6));
  // Centre (1,2) = 30: 50 20 0 | 30 _ 0 | 20 90 0 -> darker: 20, 0, 0, 20, 0 (30 is not).
  EXPECT_EQ(codes.ptr<uint64_t>(1)[2], (1u << 1) | (1u << 2) | (1u << 4) | (1u << 5) | (1u << 7));
  // Row 0 and column 0 have no whole window.
  EXPECT_EQ(codes.ptr<uint64_t>(0)[1], 0u);
  EXPECT_EQ(codes.ptr<uint64_t>(1)[0], 0u);
}

// Census is blind to gain and offset between the cameras; plain SAD is not.
TEST(CostVolumeMatcher, CensusFindsTheShiftUnderABrightnessChange) {
  cv::Mat left, right;
  makePair(60, 120, CV_8UC1, 9, 5, &left, &right);
  cv::Mat darker;
  right.convertTo(darker, CV_8U, 0.55, 12);  // another exposure
  MatcherOptions o;
  o.disparity_range = 24;
  o.window_size = 5;
  o.prefilter = Prefilter::kNone;
  o.subpixel = Subpixel::kOff;
  auto shareCorrect = [&](MatchingCost cost) {
    o.cost = cost;
    o.aggregation = Aggregation::kWindow;
    MatchingEvidence e;
    if (cost == MatchingCost::kSad) {
      // The thesis's block matcher: the same rules for SAD over the window.
      SadMatcher m;
      EXPECT_TRUE(m.setOptions(o).ok());
      EXPECT_TRUE(m.compute(left, darker, &e).ok());
    } else {
      CostVolumeMatcher m;
      EXPECT_TRUE(m.setOptions(o).ok());
      EXPECT_TRUE(m.compute(left, darker, &e).ok());
    }
    int good = 0, all = 0;
    for (int y = 10; y < 50; ++y) {
      for (int x = 40; x < 110; ++x) {
        ++all;
        good += e.best_disparity.at<int16_t>(y, x) == 9;
      }
    }
    return static_cast<double>(good) / all;
  };
  const double census = shareCorrect(MatchingCost::kCensus);
  const double sad = shareCorrect(MatchingCost::kSad);
  EXPECT_GT(census, 0.97);
  EXPECT_LT(sad, 0.5);
}

// Semi-global aggregation carries the match across a textureless band where windows fail.
TEST(CostVolumeMatcher, SemiGlobalPathsBridgeATexturelessBand) {
  cv::Mat left, right;
  makePair(60, 140, CV_8UC1, 8, 9, &left, &right);
  // A flat band, the same in both views, 24 rows high.
  left(cv::Rect(0, 18, 140, 24)).setTo(128);
  right(cv::Rect(0, 18, 140, 24)).setTo(128);
  MatcherOptions o;
  o.cost = MatchingCost::kCensus;
  o.window_size = 1;
  o.census_width = 5, o.census_height = 5;
  o.disparity_range = 24;
  o.sgm_p1 = 4, o.sgm_p2 = 60;
  auto shareCorrect = [&](Aggregation a) {
    o.aggregation = a;
    CostVolumeMatcher m;
    EXPECT_TRUE(m.setOptions(o).ok());
    MatchingEvidence e;
    EXPECT_TRUE(m.compute(left, right, &e).ok());
    int good = 0, all = 0;
    for (int y = 22; y < 38; ++y) {
      for (int x = 40; x < 130; ++x) {
        ++all;
        good += e.best_disparity.at<int16_t>(y, x) == 8;
      }
    }
    return static_cast<double>(good) / all;
  };
  EXPECT_LT(shareCorrect(Aggregation::kWindow), 0.2);
  EXPECT_GT(shareCorrect(Aggregation::kSgm8), 0.95);
  EXPECT_GT(shareCorrect(Aggregation::kSgm4), 0.9);
}

TEST(CostVolumeMatcher, RejectsOptionsWithReasons) {
  MatcherOptions o;
  o.window_size = 1;
  EXPECT_NE(validate(o).message().find("window_size 1 needs a census cost"), std::string::npos);
  o.cost = MatchingCost::kCensus;
  EXPECT_TRUE(validate(o).ok());
  o.census_width = 9, o.census_height = 9;
  EXPECT_NE(validate(o).message().find("census window 9x9"), std::string::npos);
  o.census_height = 4;
  EXPECT_NE(validate(o).message().find("census window 9x4"), std::string::npos);
  o.census_height = 7;
  o.aggregation = Aggregation::kSgm8;
  o.sgm_p1 = 100, o.sgm_p2 = 100;
  EXPECT_NE(validate(o).message().find("0 <= sgm_p1 < sgm_p2"), std::string::npos);
  o.sgm_p1 = 8, o.sgm_p2 = 96, o.sgm_p2_gradient = 300;
  EXPECT_NE(validate(o).message().find("sgm_p2_gradient 300"), std::string::npos);
  o.sgm_p2_gradient = 0;
  o.cost = MatchingCost::kCensusSad;
  o.prefilter = Prefilter::kNone;
  o.window_size = 9;  // (62 + 255) * 81 per window: no room in 16 bits
  EXPECT_NE(validate(o).message().find("do not fit 16 bits"), std::string::npos);

  CostVolumeMatcher m;
  o = MatcherOptions();
  o.cost = MatchingCost::kCensus;
  o.window_size = 3;  // with the 9x7 census window: 11x9 pixels at least
  ASSERT_TRUE(m.setOptions(o).ok());
  MatchingEvidence e;
  cv::Mat small(10, 10, CV_8UC1, cv::Scalar(3));
  const Status s = m.compute(small, small, &e);
  EXPECT_NE(s.message().find("smaller than the window and census window"), std::string::npos) << s.message();
  cv::Mat colour(40, 40, CV_8UC3, cv::Scalar(0));
  EXPECT_FALSE(m.compute(colour, colour, &e).ok());
}

}  // namespace
}  // namespace embedded_stereo
