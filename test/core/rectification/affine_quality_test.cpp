// Disparity quality after affine rectification with the ESTIMATED correction is within 1 point
// (bad > 1 px over the non-occluded ground truth) of the same misaligned pair rectified with the
// EXACT correction, both through AffineRectifier (issue 9): the interpolation alone costs a few
// points against the untouched pair, so the exact correction is the fair reference. Aloe, and
// cones / teddy from ../shared/data when present.
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include "embedded_stereo/backends/cpu_backend.h"
#include "embedded_stereo/core/confidence_filter.h"
#include "embedded_stereo/core/evaluation/disparity_metrics.h"
#include "embedded_stereo/core/rectification/affine_estimation.h"
#include "embedded_stereo/core/rectification/affine_rectifier.h"
#include "affine_test_scenes.h"

namespace embedded_stereo {
namespace {

using testing_support::GroundTruthScene;

constexpr double kBadThreshold = 1.0;  // pixels
constexpr double kMaxLoss = 0.01;      // 1 point of bad-pixel rate

// As test/core/quality_test.cpp: 64 disparities, widened by 16 until the ground truth fits.
int disparityRangeFor(const GroundTruthScene& scene) {
  int range = 64;
  while (range - 1 < scene.max_disparity) range += 16;
  return range;
}

// The default pipeline (CpuBackend with MatcherOptions{} but the range, ConfidenceFilter with
// ConfidenceOptions{}), evaluated against the scene's ground truth over nonocc.
void matchAndEvaluate(const GroundTruthScene& scene, const cv::Mat& left_grey, const cv::Mat& right_grey,
                      DisparityMetrics* metrics) {
  ConfidenceFilter filter;
  ASSERT_TRUE(filter.setOptions(ConfidenceOptions{}).ok());
  MatcherOptions matcher_options;
  matcher_options.disparity_range = disparityRangeFor(scene);
  CpuBackend backend;
  Status s = backend.configure(matcher_options, filter.evidenceRequest());
  ASSERT_TRUE(s.ok()) << s.message();
  MatchingEvidence evidence;
  s = backend.compute(left_grey, right_grey, &evidence);
  ASSERT_TRUE(s.ok()) << s.message();
  cv::Mat disparity, confidence;
  ConfidenceStatistics statistics;
  s = filter.apply(evidence, &disparity, &confidence, &statistics);
  ASSERT_TRUE(s.ok()) << s.message();
  s = evaluateDisparity(disparity, scene.gt, scene.nonocc, kBadThreshold, metrics);
  ASSERT_TRUE(s.ok()) << s.message();
}

void rectify(const cv::Mat& raw, const AffineCorrection& correction, cv::Mat* rectified) {
  AffineRectifier rectifier;
  Status s = rectifier.configure(correction, raw.size());
  ASSERT_TRUE(s.ok()) << s.message();
  s = rectifier.apply(raw, rectified);
  ASSERT_TRUE(s.ok()) << s.message();
}

TEST(AffineQualityTest, EstimatedCorrectionWithinOnePointOfTheExactOne) {
  const std::vector<GroundTruthScene> scenes = affine_test::rectifiedScenes();
  if (scenes.empty()) GTEST_SKIP() << "no rectified pair with ground truth available";
  AffineCorrection truth;
  truth.roll_degrees = 1.5;
  truth.ty = 3.2;
  truth.tx = -2.7;
  std::printf("\nbad = |d - gt| > 1 px over nonocc among valid pixels\n");
  std::printf("%-6s | %9s %8s | %9s %8s | %9s %8s | %s\n", "scene", "untouched", "density", "exact",
              "density", "estimated", "density", "misaligned, uncorrected");
  for (const GroundTruthScene& scene : scenes) {
    SCOPED_TRACE(scene.name);
    cv::Mat left, right;
    cv::cvtColor(scene.left, left, cv::COLOR_BGR2GRAY);
    cv::cvtColor(scene.right, right, cv::COLOR_BGR2GRAY);
    const cv::Mat raw = affine_test::misalignedRight(right, truth);

    AffineEstimate estimate;
    const Status s = estimateAffineCorrection({{left, raw, scene.gt}}, AffineEstimationOptions{}, &estimate);
    ASSERT_TRUE(s.ok()) << s.message();
    ASSERT_TRUE(estimate.tx_from_reference);

    cv::Mat exact, estimated;
    ASSERT_NO_FATAL_FAILURE(rectify(raw, truth, &exact));
    ASSERT_NO_FATAL_FAILURE(rectify(raw, estimate.correction, &estimated));
    DisparityMetrics untouched_q, exact_q, estimated_q, uncorrected_q;
    ASSERT_NO_FATAL_FAILURE(matchAndEvaluate(scene, left, right, &untouched_q));
    ASSERT_NO_FATAL_FAILURE(matchAndEvaluate(scene, left, exact, &exact_q));
    ASSERT_NO_FATAL_FAILURE(matchAndEvaluate(scene, left, estimated, &estimated_q));
    ASSERT_NO_FATAL_FAILURE(matchAndEvaluate(scene, left, raw, &uncorrected_q));
    std::printf("%-6s | %8.2f%% %7.2f%% | %8.2f%% %7.2f%% | %8.2f%% %7.2f%% | %.2f%% bad, %.2f%% dense\n",
                scene.name.c_str(), 100 * untouched_q.bad_rate, 100 * untouched_q.density,
                100 * exact_q.bad_rate, 100 * exact_q.density, 100 * estimated_q.bad_rate,
                100 * estimated_q.density, 100 * uncorrected_q.bad_rate, 100 * uncorrected_q.density);
    EXPECT_LE(estimated_q.bad_rate, exact_q.bad_rate + kMaxLoss);
    EXPECT_GE(estimated_q.density, exact_q.density - kMaxLoss);
    // The misalignment matters: without the correction the pair matches clearly worse.
    EXPECT_GT(uncorrected_q.bad_or_missing_rate, estimated_q.bad_or_missing_rate + 0.05);
  }
}

}  // namespace
}  // namespace embedded_stereo
