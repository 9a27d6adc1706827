// The FPGA backend on the in-process device model against the CPU backend: every evidence
// plane bit for bit, over the parameter space the device supports, across band boundaries,
// and on real scenes (the thesis's 352x288 / 32 / 7x7 plain SAD and the defaults).
#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>

#include <random>
#include <string>

#include "../support/test_data.h"
#include "fpga_evidence_checks.h"
#include "embedded_stereo/backends/cpu_backend.h"
#include "embedded_stereo/backends/fpga_backend.h"
#include "embedded_stereo/core/grey_image.h"
#include "embedded_stereo/core/subpixel.h"
#include "../../src/backends/fpga/fpga_driver.h"

namespace embedded_stereo {
namespace {

std::string describe(const MatcherOptions& o, const cv::Size& size) {
  return std::to_string(size.width) + "x" + std::to_string(size.height) + " window " +
         std::to_string(o.window_size) + " range " + std::to_string(o.min_disparity) + "+" +
         std::to_string(o.disparity_range) + " prefilter " + toString(o.prefilter) + " cap " +
         std::to_string(o.prefilter_cap) + " subpixel " + toString(o.subpixel);
}

// Matches with both backends and compares; the FPGA frame must come from the device.
void expectBitExact(const cv::Mat& left, const cv::Mat& right, const MatcherOptions& o,
                    const EvidenceRequest& request = {}) {
  const std::string what = describe(o, left.size());
  FpgaBackend fpga;
  ASSERT_TRUE(fpga.initialize({{"device", "model"}, {"fallback", "none"}}).ok());
  Status s = fpga.configure(o, request);
  ASSERT_TRUE(s.ok()) << what << ": " << s.message();
  CpuBackend cpu;
  ASSERT_TRUE(cpu.configure(o, request).ok()) << what;
  MatchingEvidence a, b;
  s = fpga.compute(left, right, &a);
  ASSERT_TRUE(s.ok()) << what << ": " << s.message();
  EXPECT_EQ(a.backend, "fpga") << what;
  ASSERT_TRUE(cpu.compute(left, right, &b).ok()) << what;
  expectSameEvidence(a, b, what);
  if (request.texture) {
    EXPECT_EQ(cv::norm(a.texture, b.texture, cv::NORM_INF), 0) << what << ": texture";
  }
}

TEST(FpgaModel, EqualsTheCpuBackendOverTheSupportedParameterSpace) {
  std::mt19937 rng(20261216);
  const cv::Size sizes[] = {{11, 11}, {17, 13}, {64, 48}, {101, 37}, {160, 90}, {640, 24}};
  const int windows[] = {3, 5, 7, 9, 11};
  const int ranges[] = {1, 2, 5, 16, 17, 33, 64, 128};
  const int mins[] = {0, 0, -7, 3, -128};
  const Prefilter prefilters[] = {Prefilter::kNone, Prefilter::kSobelX};
  const int caps[] = {1, 9, 31, 63};
  const Subpixel subpixels[] = {Subpixel::kOff, Subpixel::kEquiangular, Subpixel::kParabola};
  int cases = 0;
  for (int i = 0; i < 90; ++i) {
    const cv::Size size = sizes[rng() % 6];
    MatcherOptions o;
    o.window_size = windows[rng() % 5];
    if (o.window_size > std::min(size.width, size.height)) continue;
    o.disparity_range = ranges[rng() % 8];
    o.min_disparity = mins[rng() % 5];
    if (o.min_disparity + o.disparity_range - 1 > 255) continue;
    o.prefilter = prefilters[rng() % 2];
    o.prefilter_cap = caps[rng() % 4];
    o.subpixel = subpixels[rng() % 3];
    cv::Mat left, right;
    makePair(size.width, size.height, static_cast<int>(rng() % 20), static_cast<unsigned>(i), &left, &right);
    expectBitExact(left, right, o, {false, (i % 4) == 0});
    ++cases;
    if (HasFailure()) break;
  }
  EXPECT_GT(cases, 60);
}

// The driver's vectorised subpixel refinement against refineSubpixel(), pixel by pixel: random
// costs near the best (every rounding case of small differences), far from it (clamped
// offsets), ties and flat costs, no neighbour, no candidate, both methods.
TEST(FpgaModel, RowRefinementIsRefineSubpixelOfEachPixel) {
  std::mt19937 rng(5);
  const int n = 1 << 16;
  std::vector<int16_t> best(n), disparity(n);
  std::vector<Cost> best_cost(n);
  std::vector<uint16_t> minus(n), plus(n);
  for (int x = 0; x < n; ++x) {
    best[x] = x % 97 == 0 ? kInvalidDisparity16 : static_cast<int16_t>(static_cast<int>(rng() % 384) - 128);
    const int spread = x % 3 == 0 ? 8 : x % 3 == 1 ? 600 : 65534;
    const int c = static_cast<int>(rng() % 30000);
    best_cost[x] = best[x] == kInvalidDisparity16 ? kMaxCost : c;
    auto neighbour = [&] { return static_cast<uint16_t>(std::min<int>(c + static_cast<int>(rng() % spread), 65534)); };
    minus[x] = x % 89 == 0 ? fpga::result::kNoCost : x % 7 == 0 ? static_cast<uint16_t>(c) : neighbour();
    plus[x] = x % 83 == 0 ? fpga::result::kNoCost : x % 11 == 0 ? minus[x] : neighbour();
  }
  for (Subpixel method : {Subpixel::kEquiangular, Subpixel::kParabola}) {
    fpga::refineSubpixelRow(best.data(), best_cost.data(), minus.data(), plus.data(), method, disparity.data(), n);
    int differ = 0;
    for (int x = 0; x < n && differ < 5; ++x) {
      const int16_t expected =
          best[x] == kInvalidDisparity16
              ? kInvalidDisparity16
              : refineSubpixel(best[x], minus[x] == fpga::result::kNoCost ? kMaxCost : minus[x], best_cost[x],
                               plus[x] == fpga::result::kNoCost ? kMaxCost : plus[x], method);
      if (disparity[x] != expected) {
        ++differ;
        ADD_FAILURE() << "x " << x << ": " << disparity[x] << ", refineSubpixel " << expected << " (best "
                      << best[x] << ", costs " << minus[x] << " " << best_cost[x] << " " << plus[x] << ")";
      }
    }
  }
}

// Ties everywhere: a flat image gives equal costs for every disparity.
TEST(FpgaModel, TiesGoToTheSmallestDisparityAsOnTheCpu) {
  for (int value : {0, 128, 255}) {
    const cv::Mat flat(40, 60, CV_8UC1, cv::Scalar(value));
    MatcherOptions o;
    o.window_size = 5;
    o.disparity_range = 16;
    for (Prefilter p : {Prefilter::kNone, Prefilter::kSobelX}) {
      o.prefilter = p;
      expectBitExact(flat, flat, o);
    }
  }
  cv::Mat stripes(40, 64, CV_8UC1);
  for (int x = 0; x < stripes.cols; ++x) stripes.col(x).setTo((x / 2) % 2 ? 200 : 20);
  MatcherOptions o;
  o.window_size = 3;
  o.disparity_range = 32;
  o.prefilter = Prefilter::kNone;
  expectBitExact(stripes, stripes, o);
}

// A frame of several bands: every band boundary, the context rows of the window and of the
// prefilter included, gives what a single pass gives.
TEST(FpgaModel, BandBoundariesAreInvisible) {
  for (int window : {3, 9, 11}) {
    for (Prefilter p : {Prefilter::kNone, Prefilter::kSobelX}) {
      cv::Mat left, right;
      makePair(640, 480, 12, 7, &left, &right);
      MatcherOptions o;
      o.window_size = window;
      o.disparity_range = 64;
      o.prefilter = p;
      o.subpixel = window == 9 ? Subpixel::kOff : Subpixel::kParabola;
      ASSERT_GE(fpga::planBands(640, 480, o).size(), 3u) << "640x480 takes several bands";
      expectBitExact(left, right, o);
      if (HasFailure()) return;
    }
  }
}

// The thesis's setting (plain SAD, 352x288, 32 disparities, 7x7) on Tsukuba, and the
// defaults (config/default.yaml) on the Middlebury scenes and on Aloe at 640x480.
TEST(FpgaModel, EqualsTheCpuBackendOnRealScenes) {
  auto grey = [](const cv::Mat& image) {
    cv::Mat buffer, g;
    EXPECT_TRUE(toGrey(image, image.channels() == 3 ? PixelEncoding::kBgr8 : PixelEncoding::kMono8, &buffer, &g).ok());
    return g.clone();
  };
  testing_support::GroundTruthScene aloe;
  if (testing_support::loadAloeScene(&aloe)) {
    cv::Mat left, right;
    cv::resize(grey(aloe.left), left, cv::Size(640, 480), 0, 0, cv::INTER_AREA);
    cv::resize(grey(aloe.right), right, cv::Size(640, 480), 0, 0, cv::INTER_AREA);
    expectBitExact(left, right, MatcherOptions());  // the defaults, 640x480/64
    expectBitExact(left(cv::Rect(0, 0, 352, 288)), right(cv::Rect(0, 0, 352, 288)), [] {
      MatcherOptions o;
      o.window_size = 7;
      o.disparity_range = 32;
      o.prefilter = Prefilter::kNone;
      o.subpixel = Subpixel::kOff;
      return o;
    }());
  } else {
    std::printf("opencv-doc's Aloe pair not installed: Aloe cases skipped\n");
  }
  const std::vector<std::string> scenes = testing_support::middleburyScenes();
  if (scenes.empty()) GTEST_SKIP() << "../shared/data/middlebury absent: Middlebury cases skipped";
  for (const std::string& name : scenes) {
    testing_support::GroundTruthScene scene;
    ASSERT_TRUE(testing_support::loadMiddleburyScene(name, &scene));
    const cv::Mat left = grey(scene.left), right = grey(scene.right);
    SCOPED_TRACE(name);
    if (name == "tsukuba") {
      MatcherOptions thesis;
      thesis.window_size = 7;
      thesis.disparity_range = 32;
      thesis.prefilter = Prefilter::kNone;
      thesis.subpixel = Subpixel::kOff;
      const cv::Rect crop(0, 0, std::min(352, left.cols), std::min(288, left.rows));
      expectBitExact(left(crop), right(crop), thesis);
    }
    expectBitExact(left, right, MatcherOptions(), {false, true});
  }
}

}  // namespace
}  // namespace embedded_stereo
