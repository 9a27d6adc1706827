// The compact mode of the FPGA device (issue 21): one result word a pixel, the left-right
// check, the uniqueness check, the cost thresholds and the subpixel refinement done on the
// device. Its disparity must equal, bit for bit, the CPU backend's evidence run through the
// confidence filter with the same checks (and nothing else), over the parameter space the
// device supports, across band boundaries and on Aloe; it reads back a word a pixel; the
// host refuses words no correct core gives.
#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>

#include <cmath>
#include <cstring>
#include <random>
#include <string>

#include "../support/test_data.h"
#include "fpga_evidence_checks.h"
#include "embedded_stereo/backends/cpu_backend.h"
#include "embedded_stereo/backends/fpga_backend.h"
#include "embedded_stereo/core/confidence_filter.h"
#include "embedded_stereo/core/grey_image.h"
#include "../../src/backends/fpga/fpga_driver.h"
#include "../../src/backends/fpga/sample_verifier.h"

namespace embedded_stereo {
namespace {

using fpga::CompactChecks;

// The device's: the compact words as pixels (NaN invalid).
cv::Mat deviceDisparity(const cv::Mat& left, const cv::Mat& right, const MatcherOptions& o,
                        const ConfidenceOptions& checks, fpga::FrameReport* report = nullptr) {
  const CompactChecks c = fpga::compactChecksOf(checks);
  fpga::FpgaDriver driver;
  EXPECT_TRUE(driver.open("model", 1.0).ok());
  EXPECT_TRUE(driver.hasCompactMode());
  cv::Mat words;
  std::string reason;
  fpga::FrameReport local;
  EXPECT_EQ(driver.matchCompact(left, right, o, c, 5.0, &words, &reason, report ? report : &local),
            fpga::DeviceFault::kNone)
      << reason;
  cv::Mat out(words.size(), CV_32FC1);
  for (int y = 0; y < words.rows; ++y) {
    for (int x = 0; x < words.cols; ++x) {
      const int16_t v = words.at<int16_t>(y, x);
      out.at<float>(y, x) = v == kInvalidDisparity16 ? NAN : static_cast<float>(v) / kSubpixelScale;
    }
  }
  return out;
}

std::string describe(const MatcherOptions& o, const ConfidenceOptions& checks, const cv::Size& size) {
  const CompactChecks c = fpga::compactChecksOf(checks);
  return std::to_string(size.width) + "x" + std::to_string(size.height) + " window " + std::to_string(o.window_size) +
         " range " + std::to_string(o.min_disparity) + "+" + std::to_string(o.disparity_range) + " prefilter " +
         toString(o.prefilter) + " subpixel " + toString(o.subpixel) + " lr " + std::to_string(c.left_right) + "/" +
         std::to_string(c.left_right_max_diff) + " uniqueness " + std::to_string(c.uniqueness) + "/" +
         std::to_string(c.uniqueness_ratio) + " cost " + std::to_string(c.cost_thresholds) + " " +
         std::to_string(c.cost_low) + ".." + std::to_string(c.cost_high);
}

TEST(FpgaCompact, EqualsTheCpuBackendAndTheConfidenceFilter) {
  std::mt19937 rng(20261223);
  const int windows[] = {3, 5, 7, 9, 11};
  const int ranges[] = {1, 2, 5, 16, 33, 64};
  const int mins[] = {0, -7, 3};
  const Subpixel subpixels[] = {Subpixel::kOff, Subpixel::kEquiangular, Subpixel::kParabola};
  const double ratios[] = {0.0, 0.2, 0.15, 1.0};
  for (int i = 0; i < 60; ++i) {
    MatcherOptions o;
    o.window_size = windows[rng() % 5];
    o.disparity_range = ranges[rng() % 6];
    o.min_disparity = mins[rng() % 3];
    o.prefilter = rng() % 2 ? Prefilter::kSobelX : Prefilter::kNone;
    o.prefilter_cap = 1 + static_cast<int>(rng() % 63);
    o.subpixel = subpixels[rng() % 3];
    ConfidenceOptions c;
    c.left_right_check = rng() % 4 != 0;
    c.left_right_max_diff = static_cast<int>(rng() % 4);
    c.uniqueness_check = rng() % 4 != 0;
    c.uniqueness_ratio = ratios[rng() % 4];
    c.cost_threshold_check = rng() % 3 == 0;
    c.cost_low = (rng() % 4) * 0.5;
    c.cost_high = 2.0 + (rng() % 40);
    const int width = std::max(o.window_size, 8 + static_cast<int>(rng() % 100));
    const int height = std::max(o.window_size, 6 + static_cast<int>(rng() % 40));
    cv::Mat left, right;
    makePair(width, height, 2 + static_cast<int>(rng() % 6), 500 + i, &left, &right);
    const std::string what = describe(o, c, left.size());
    std::string first;
    EXPECT_EQ(differences(deviceDisparity(left, right, o, c), cpuDisparity(left, right, o, c), &first), 0)
        << what << ": first at " << first;
  }
}

// A frame of several bands: the bands' edges are invisible in the compact words too.
TEST(FpgaCompact, BandBoundariesAreInvisible) {
  MatcherOptions o;  // the defaults: 9x9, 64 disparities, x-Sobel, equiangular
  const ConfidenceOptions c;  // the defaults: left-right and uniqueness
  cv::Mat left, right;
  makePair(640, 1200, 9, 77, &left, &right);
  ASSERT_GT(fpga::planBands(640, 1200, o.window_size, true, 1).size(), 1u);
  std::string first;
  fpga::FrameReport report;
  EXPECT_EQ(differences(deviceDisparity(left, right, o, c, &report), cpuDisparity(left, right, o, c), &first), 0)
      << first;
  EXPECT_GT(report.bands, 1);
  // One word a pixel back over the bus: the inputs (a word two pixels, each image, the bands'
  // context rows twice) and the result plane, besides the registers.
  const double pixels = 640.0 * (1200 - 8);
  EXPECT_LT(static_cast<double>(report.bus_words), 1.05 * 2 * 320 * 1200 + pixels + 64 * report.bands);
}

// The thesis's setting and the defaults on Aloe.
TEST(FpgaCompact, EqualsTheCpuOnAloe) {
  testing_support::GroundTruthScene aloe;
  if (!testing_support::loadAloeScene(&aloe)) GTEST_SKIP() << "opencv-doc's Aloe pair not installed";
  auto grey = [](const cv::Mat& image) {
    cv::Mat buffer, g;
    EXPECT_TRUE(toGrey(image, image.channels() == 3 ? PixelEncoding::kBgr8 : PixelEncoding::kMono8, &buffer, &g).ok());
    return g.clone();
  };
  const struct {
    cv::Size size;
    int window, range;
    bool defaults;
  } cases[] = {{{352, 288}, 7, 32, false}, {{352, 288}, 9, 64, true}};
  for (const auto& k : cases) {
    cv::Mat left, right;
    cv::resize(grey(aloe.left), left, k.size, 0, 0, cv::INTER_AREA);
    cv::resize(grey(aloe.right), right, k.size, 0, 0, cv::INTER_AREA);
    MatcherOptions o;
    o.window_size = k.window;
    o.disparity_range = k.range;
    if (!k.defaults) {
      o.prefilter = Prefilter::kNone;
      o.subpixel = Subpixel::kOff;
    }
    ConfidenceOptions c;
    c.left_right_check = c.uniqueness_check = k.defaults;
    std::string first;
    EXPECT_EQ(differences(deviceDisparity(left, right, o, c), cpuDisparity(left, right, o, c), &first), 0)
        << k.size << "/" << k.range << "/" << k.window << ": " << first;
  }
}

ConfidenceOptions compactOptions() {
  ConfidenceOptions c;  // the defaults: left-right (1 px) and uniqueness (0.2)
  c.cost_threshold_check = true;
  c.cost_low = 0.5;
  c.cost_high = 40.0;
  return c;
}

// Through the backend, with a device that fails or lies every other frame: every frame equal to
// the CPU's, from the device in compact mode or from the fallback with the same checks.
TEST(FpgaCompact, TheBackendLosesNoFrameAndPublishesNoWrongOne) {
  MatcherOptions o;
  o.window_size = 7;
  o.disparity_range = 16;
  const ConfidenceOptions c = compactOptions();
  ASSERT_TRUE(FpgaBackend::compactFits(c));
  for (const char* device : {"model", "model:garbage:2", "model:input:2", "model:checksum:2", "model:hang:2"}) {
    FpgaBackend fpga;
    ASSERT_TRUE(fpga.initialize({{"device", device}, {"device_timeout", "0.05"}}).ok());
    ASSERT_TRUE(fpga.configure(o).ok());
    for (int i = 0; i < 4; ++i) {
      cv::Mat left, right, disparity;
      shiftedFrame(i, &left, &right);
      std::string producer, first;
      ASSERT_TRUE(fpga.computeCompact(left, right, c, &disparity, &producer).ok()) << device;
      EXPECT_EQ(differences(disparity, cpuDisparity(left, right, o, c), &first), 0)
          << device << " frame " << i << " from " << producer << ": " << first;
      const bool faulty = std::string(device) != "model" && i % 2 == 1;
      EXPECT_EQ(producer == "fpga (compact)", !faulty) << device << " frame " << i << ": " << producer;
    }
  }
}

TEST(FpgaCompact, OptionsTheDeviceCannotRunStayOnTheHost) {
  ConfidenceOptions c;
  EXPECT_TRUE(FpgaBackend::compactFits(c));
  c.texture_check = true;
  EXPECT_FALSE(FpgaBackend::compactFits(c));
  c = ConfidenceOptions();
  c.min_confidence = 0.3;
  EXPECT_FALSE(FpgaBackend::compactFits(c));
  c = ConfidenceOptions();
  c.fill = FillStrategy::kNearest;
  EXPECT_FALSE(FpgaBackend::compactFits(c));
  FpgaBackend fpga;
  ASSERT_TRUE(fpga.initialize({{"device", "model"}}).ok());
  ASSERT_TRUE(fpga.configure(MatcherOptions()).ok());
  cv::Mat left, right, disparity;
  shiftedFrame(0, &left, &right);
  std::string producer;
  EXPECT_FALSE(fpga.computeCompact(left, right, c, &disparity, &producer).ok());
}

// The sample of the compact mode finds words wrong in 1 % of the pixels.
TEST(FpgaCompact, TheSampleFindsWrongWords) {
  MatcherOptions o;
  o.window_size = 7;
  o.disparity_range = 24;
  const CompactChecks c = fpga::compactChecksOf(compactOptions());
  cv::Mat left, right;
  makePair(160, 120, 6, 41, &left, &right);
  fpga::FpgaDriver driver;
  ASSERT_TRUE(driver.open("model", 1.0).ok());
  cv::Mat words;
  std::string reason;
  fpga::FrameReport report;
  ASSERT_EQ(driver.matchCompact(left, right, o, c, 5.0, &words, &reason, &report), fpga::DeviceFault::kNone);
  fpga::SampleVerifier verifier;
  for (uint32_t seed = 0; seed < 5; ++seed) EXPECT_EQ(verifier.verifyCompact(left, right, o, c, words, seed, 512, &reason), 0) << reason;
  std::mt19937 rng(9);
  const int r = o.window_size / 2, n = (left.cols - 2 * r) * (left.rows - 2 * r) / 100;
  for (int i = 0; i < n; ++i) {
    int16_t& w = words.at<int16_t>(r + rng() % (left.rows - 2 * r), r + rng() % (left.cols - 2 * r));
    w = w == kInvalidDisparity16 ? static_cast<int16_t>(3 * kSubpixelScale) : kInvalidDisparity16;
  }
  int caught = 0;
  for (uint32_t seed = 0; seed < 20; ++seed) caught += verifier.verifyCompact(left, right, o, c, words, seed, 512, &reason) > 0;
  EXPECT_GE(caught, 19) << reason;
}

TEST(FpgaCompact, WordsNoCorrectCoreGivesAreRefused) {
  const int W = 40, window = 5, dmin = -3, range = 20;
  std::vector<uint16_t> row(W, static_cast<uint16_t>(kInvalidDisparity16));
  row[10] = static_cast<uint16_t>(5 * kSubpixelScale + 3);
  EXPECT_TRUE(fpga::checkCompactRow(row.data(), W, window, dmin, range));
  std::vector<uint16_t> lie = row;
  lie[1] = 0;  // a disparity at a pixel whose window leaves the row
  EXPECT_FALSE(fpga::checkCompactRow(lie.data(), W, window, dmin, range));
  lie = row;
  lie[10] = static_cast<uint16_t>((dmin + range) * kSubpixelScale);  // beyond the range
  EXPECT_FALSE(fpga::checkCompactRow(lie.data(), W, window, dmin, range));
  lie = row;
  lie[10] = static_cast<uint16_t>(static_cast<int16_t>(dmin * kSubpixelScale - kSubpixelScale));
  EXPECT_FALSE(fpga::checkCompactRow(lie.data(), W, window, dmin, range));
  std::mt19937 rng(3);
  int passed = 0;
  for (int n = 0; n < 500; ++n) {
    for (uint16_t& w : lie) w = static_cast<uint16_t>(rng());
    passed += fpga::checkCompactRow(lie.data(), W, window, dmin, range);
  }
  EXPECT_EQ(passed, 0);
}

// The registers refuse checks beyond their ranges (the backend then uses the evidence mode).
TEST(FpgaCompact, ChecksBeyondTheRegistersDoNotFit) {
  CompactChecks c;
  EXPECT_TRUE(fpga::compactChecksFit(c));
  c.left_right_max_diff = 300;
  EXPECT_FALSE(fpga::compactChecksFit(c));
  c = CompactChecks();
  c.uniqueness_ratio = 10.5;
  EXPECT_FALSE(fpga::compactChecksFit(c));
}

}  // namespace
}  // namespace embedded_stereo
