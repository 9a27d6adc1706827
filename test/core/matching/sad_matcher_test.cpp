// SadMatcher against the brute-force reference, bit for bit, over the parameter space.
#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>

#include "embedded_stereo/core/sad_matcher.h"
#include "../../support/test_data.h"
#include "../../support/evidence_checks.h"

namespace embedded_stereo {
namespace {

using testing_support::randomImage;

// A right image that is the left shifted by `shift` pixels plus noise, so matches are real.
cv::Mat shiftedCopy(const cv::Mat& left, int shift, unsigned seed) {
  cv::Mat right(left.size(), left.type());
  cv::Mat noise = randomImage(left.rows, left.cols, left.type(), seed);
  for (int y = 0; y < left.rows; ++y) {
    for (int x = 0; x < left.cols; ++x) {
      const int sx = std::min(std::max(x + shift, 0), left.cols - 1);
      if (left.depth() == CV_8U) {
        right.at<uint8_t>(y, x) = cv::saturate_cast<uint8_t>(left.at<uint8_t>(y, sx) + (noise.at<uint8_t>(y, x) % 9) - 4);
      } else {
        right.at<uint16_t>(y, x) = cv::saturate_cast<uint16_t>(left.at<uint16_t>(y, sx) + (noise.at<uint16_t>(y, x) % 2049) - 1024);
      }
    }
  }
  return right;
}

using testing_support::expectPlaneEqual;

using testing_support::expectSameEvidence;

struct Case {
  int rows, cols, window, min_disparity, range, type;
  Subpixel subpixel;
  int threads;
};

std::string describe(const Case& c) {
  return std::to_string(c.cols) + "x" + std::to_string(c.rows) + " window " + std::to_string(c.window) +
         " dmin " + std::to_string(c.min_disparity) + " range " + std::to_string(c.range) +
         (c.type == CV_16UC1 ? " mono16" : " mono8") + " subpixel " + toString(c.subpixel) +
         " threads " + std::to_string(c.threads);
}

void runCaseWithKernel(const Case& c, unsigned seed);

// Every case runs with every SIMD kernel this CPU has.
void runCase(const Case& c, unsigned seed) {
  for (const std::string& simd : SadMatcher::availableSimd()) {
    ASSERT_TRUE(SadMatcher::forceSimd(simd).ok());
    SCOPED_TRACE("simd " + simd);
    runCaseWithKernel(c, seed);
  }
  ASSERT_TRUE(SadMatcher::forceSimd("").ok());
}

void runCaseWithKernel(const Case& c, unsigned seed) {
  const cv::Mat left = randomImage(c.rows, c.cols, c.type, seed, 7);
  cv::Mat smooth;
  cv::GaussianBlur(left, smooth, cv::Size(3, 3), 0.8);  // some correlation between neighbours
  const cv::Mat right = shiftedCopy(smooth, -(c.min_disparity + c.range / 2), seed + 1);
  MatcherOptions o;
  o.window_size = c.window;
  o.min_disparity = c.min_disparity;
  o.disparity_range = c.range;
  o.subpixel = c.subpixel;
  o.threads = c.threads;
  EvidenceRequest request;
  request.small_window = c.window >= 5;
  MatchingEvidence ref, got;
  const Status reference = computeReferenceEvidence(smooth, right, o, request, &ref);
  ASSERT_TRUE(reference.ok()) << reference.message();
  SadMatcher matcher;
  ASSERT_TRUE(matcher.setOptions(o).ok());
  matcher.setRequest(request);
  const Status s = matcher.compute(smooth, right, &got);
  ASSERT_TRUE(s.ok()) << s.message();
  expectSameEvidence(got, ref, describe(c));
  if (request.small_window) {
    expectPlaneEqual(got.small_window_disparity, ref.small_window_disparity, "small_window_disparity", describe(c));
  }
}

TEST(SadMatcher, EqualsReferenceForEveryWindow) {
  for (int w = 3; w <= 21; w += 2) runCase({37, 53, w, 0, 12, CV_8UC1, Subpixel::kEquiangular, 1}, 100 + w);
}

TEST(SadMatcher, EqualsReferenceForMono16AndWideWindows) {
  runCase({31, 45, 17, 0, 9, CV_8UC1, Subpixel::kParabola, 1}, 7);
  runCase({31, 45, 7, -3, 11, CV_16UC1, Subpixel::kEquiangular, 1}, 8);
  runCase({31, 45, 21, 2, 5, CV_16UC1, Subpixel::kOff, 2}, 9);
}

TEST(SadMatcher, EqualsReferenceForNegativeAndOddRanges) {
  runCase({29, 61, 5, -8, 13, CV_8UC1, Subpixel::kEquiangular, 1}, 11);
  runCase({29, 61, 7, -20, 7, CV_8UC1, Subpixel::kOff, 1}, 12);
  runCase({29, 61, 9, 5, 1, CV_8UC1, Subpixel::kEquiangular, 1}, 13);
  runCase({29, 61, 3, 3, 2, CV_8UC1, Subpixel::kParabola, 1}, 14);
  runCase({29, 67, 7, 0, 33, CV_8UC1, Subpixel::kEquiangular, 3}, 15);
}

TEST(SadMatcher, EqualsReferenceOnTinyImagesAndHugeRanges) {
  runCase({3, 3, 3, 0, 4, CV_8UC1, Subpixel::kOff, 1}, 21);
  runCase({9, 10, 9, -2, 5, CV_8UC1, Subpixel::kEquiangular, 1}, 22);
  runCase({12, 17, 5, 0, 40, CV_8UC1, Subpixel::kEquiangular, 1}, 23);  // range wider than image
  runCase({12, 17, 5, 30, 8, CV_8UC1, Subpixel::kEquiangular, 1}, 24);  // no candidate anywhere
}

// Ranges that fill whole blocks of lanes (16, 32, 64, 128: every block count the kernels
// unroll the unmasked interior for, on 16- and 32-bit lanes), on images wide enough to have
// interior columns.
TEST(SadMatcher, EqualsReferenceInTheUnmaskedInterior) {
  runCase({14, 60, 9, 0, 16, CV_8UC1, Subpixel::kEquiangular, 1}, 41);
  runCase({14, 110, 9, -5, 32, CV_8UC1, Subpixel::kEquiangular, 1}, 42);
  runCase({14, 150, 7, 3, 64, CV_8UC1, Subpixel::kParabola, 1}, 43);
  runCase({12, 230, 9, 0, 128, CV_8UC1, Subpixel::kEquiangular, 2}, 44);
  runCase({20, 110, 17, 0, 32, CV_8UC1, Subpixel::kEquiangular, 1}, 45);  // 32-bit lanes
}

TEST(SadMatcher, ThreadsGiveIdenticalResults) {
  for (int threads : {2, 4, 7}) runCase({64, 79, 9, 0, 24, CV_8UC1, Subpixel::kEquiangular, threads}, 30 + threads);
}

TEST(SadMatcher, RepeatedCallsReuseBuffersAndStayExact) {
  const cv::Mat left = randomImage(40, 50, CV_8UC1, 1);
  const cv::Mat right = shiftedCopy(left, -4, 2);
  MatcherOptions o;
  o.window_size = 7;
  o.disparity_range = 16;
  SadMatcher m;
  ASSERT_TRUE(m.setOptions(o).ok());
  MatchingEvidence first, second, ref;
  ASSERT_TRUE(m.compute(left, right, &first).ok());
  const void* data = first.best_cost.data;
  ASSERT_TRUE(m.compute(left, right, &first).ok());
  EXPECT_EQ(data, first.best_cost.data);
  ASSERT_TRUE(computeReferenceEvidence(left, right, o, {}, &ref).ok());
  expectSameEvidence(first, ref, "repeat");
}

TEST(SadMatcher, RecoversAKnownShift) {
  const cv::Mat left = randomImage(60, 90, CV_8UC1, 5);
  cv::Mat right;
  // right(x) = left(x + 6): every pixel has disparity 6.
  cv::Mat shift = (cv::Mat_<double>(2, 3) << 1, 0, 6, 0, 1, 0);
  cv::warpAffine(left, right, shift, left.size(), cv::INTER_NEAREST | cv::WARP_INVERSE_MAP,
                 cv::BORDER_REPLICATE);
  MatcherOptions o;
  o.window_size = 7;
  o.disparity_range = 16;
  SadMatcher m;
  ASSERT_TRUE(m.setOptions(o).ok());
  MatchingEvidence e;
  ASSERT_TRUE(m.compute(left, right, &e).ok());
  int correct = 0, valid = 0;
  for (int y = 3; y < 57; ++y) {
    for (int x = 3 + 16; x < 87; ++x) {
      ++valid;
      correct += e.best_disparity.at<int16_t>(y, x) == 6 && e.best_cost.at<int32_t>(y, x) == 0;
    }
  }
  EXPECT_EQ(correct, valid);
}

TEST(SadMatcher, ForcingAnUnknownKernelFails) {
  EXPECT_FALSE(SadMatcher::forceSimd("neon-on-x86").ok());
  const std::string baseline = SadMatcher::availableSimd().front();
#if defined(__aarch64__)
  EXPECT_EQ(baseline, "neon");
#else
  EXPECT_EQ(baseline, "baseline");
#endif
  EXPECT_TRUE(SadMatcher::forceSimd(baseline).ok());
  EXPECT_EQ(SadMatcher::simdName(), baseline);
  EXPECT_TRUE(SadMatcher::forceSimd("").ok());
}

TEST(SadMatcher, RejectsBadInputWithReasons) {
  SadMatcher m;
  MatchingEvidence e;
  const cv::Mat a = randomImage(20, 30, CV_8UC1, 1);
  EXPECT_NE(m.compute(a, randomImage(20, 31, CV_8UC1, 2), &e).message().find("31x20"), std::string::npos);
  EXPECT_FALSE(m.compute(a, randomImage(20, 30, CV_16UC1, 2), &e).ok());
  EXPECT_FALSE(m.compute(cv::Mat(20, 30, CV_8UC3), cv::Mat(20, 30, CV_8UC3), &e).ok());
  EXPECT_NE(m.compute(randomImage(5, 30, CV_8UC1, 1), randomImage(5, 30, CV_8UC1, 1), &e).message().find("smaller"),
            std::string::npos);
  EXPECT_FALSE(m.compute(cv::Mat(), cv::Mat(), &e).ok());
  MatcherOptions o;
  o.window_size = 8;
  EXPECT_NE(m.setOptions(o).message().find("odd"), std::string::npos);
  EXPECT_EQ(m.options().window_size, MatcherOptions().window_size);
  o.window_size = 23;
  EXPECT_FALSE(m.setOptions(o).ok());
  o = MatcherOptions();
  o.disparity_range = 0;
  EXPECT_FALSE(m.setOptions(o).ok());
}

// A stripe's column sums must fit one buffer: 2 x 270000 x 1024 uint32 sums (17x17 windows
// take 32-bit costs) is over 2^31 bytes; refused with the reason, and the matcher stays usable.
TEST(SadMatcher, RefusesImagesTooWideForItsBuffers) {
  MatcherOptions o;
  o.window_size = 17;
  o.disparity_range = 1024;
  o.threads = 1;
  SadMatcher m;
  ASSERT_TRUE(m.setOptions(o).ok());
  MatchingEvidence e;
  const cv::Mat wide(17, 270000, CV_8UC1, cv::Scalar(0));
  const Status s = m.compute(wide, wide, &e);
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.message().find("MiB of column sums"), std::string::npos) << s.message();
  const cv::Mat left = randomImage(30, 60, CV_8UC1, 3);
  const cv::Mat right = shiftedCopy(left, -4, 2);
  o.disparity_range = 16;
  ASSERT_TRUE(m.setOptions(o).ok());
  ASSERT_TRUE(m.compute(left, right, &e).ok());
  MatchingEvidence ref;
  ASSERT_TRUE(computeReferenceEvidence(left, right, o, {}, &ref).ok());
  expectSameEvidence(e, ref, "after the refusal");
}

}  // namespace
}  // namespace embedded_stereo
