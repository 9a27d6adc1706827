// Quality with default parameters against OpenCV StereoBM with stereo_image_proc's defaults, on
// the Middlebury scenes in ../shared/data (if present) and Debian's Aloe pair (issue 2): the
// median over the scenes of our bad-pixel rate (|d - gt| > 1 over nonocc, valid pixels only)
// must not exceed StereoBM's, and our median density must not fall below StereoBM's; so must
// each scene's.
#include <algorithm>
#include <cstdio>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <opencv2/core.hpp>

#include "embedded_stereo/backends/cpu_backend.h"
#include "embedded_stereo/core/confidence_filter.h"
#include "embedded_stereo/core/evaluation/disparity_metrics.h"
#include "embedded_stereo/core/evaluation/stereo_bm_anchor.h"
#include "embedded_stereo/core/grey_image.h"
#include "../support/test_data.h"

namespace embedded_stereo {
namespace {

using testing_support::GroundTruthScene;

constexpr double kBadThreshold = 1.0;  // pixels (Middlebury v2 "bad 1.0")

struct SceneQuality {
  std::string name;
  cv::Size size;
  int disparity_range = 0;
  DisparityMetrics ours;
  DisparityMetrics stereo_bm;
};

// stereo_image_proc's default range (64, min_disparity 0), widened in steps of 16 (StereoBM's
// granularity) when the scene's ground truth goes beyond it; the same range for both methods.
int disparityRangeFor(const GroundTruthScene& scene) {
  int range = 64;
  while (range - 1 < scene.max_disparity) range += 16;
  return range;
}

// Our pipeline with default options: CpuBackend (MatcherOptions{} but the range) + ConfidenceFilter
// (ConfidenceOptions{}).
void runOurDefaults(const cv::Mat& left_grey, const cv::Mat& right_grey, int disparity_range,
                    cv::Mat* disparity) {
  ConfidenceFilter filter;
  ASSERT_TRUE(filter.setOptions(ConfidenceOptions{}).ok());
  MatcherOptions matcher_options;
  matcher_options.disparity_range = disparity_range;
  CpuBackend backend;
  const Status configured = backend.configure(matcher_options, filter.evidenceRequest());
  ASSERT_TRUE(configured.ok()) << configured.message();
  MatchingEvidence evidence;
  const Status matched = backend.compute(left_grey, right_grey, &evidence);
  ASSERT_TRUE(matched.ok()) << matched.message();
  cv::Mat confidence;
  ConfidenceStatistics statistics;
  const Status filtered = filter.apply(evidence, disparity, &confidence, &statistics);
  ASSERT_TRUE(filtered.ok()) << filtered.message();
}

void runStereoBmDefaults(const cv::Mat& left_grey, const cv::Mat& right_grey,
                         int disparity_range, cv::Mat* disparity) {
  StereoBmOptions options;  // stereo_image_proc's defaults
  options.disparity_range = disparity_range;
  StereoBmAnchor stereo_bm;
  const Status configured = stereo_bm.setOptions(options);
  ASSERT_TRUE(configured.ok()) << configured.message();
  const Status matched = stereo_bm.compute(left_grey, right_grey, disparity);
  ASSERT_TRUE(matched.ok()) << matched.message();
}

void evaluateScene(const GroundTruthScene& scene, SceneQuality* quality) {
  quality->name = scene.name;
  quality->size = scene.left.size();
  quality->disparity_range = disparityRangeFor(scene);
  // One grey conversion for both: stereo_image_proc matches the mono8 image_rect, which is
  // OpenCV's BGR->grey of the colour image, as toGrey() computes it.
  cv::Mat left_grey, right_grey;
  ASSERT_TRUE(toGrey(scene.left, PixelEncoding::kBgr8, &left_grey, &left_grey).ok());
  ASSERT_TRUE(toGrey(scene.right, PixelEncoding::kBgr8, &right_grey, &right_grey).ok());

  cv::Mat ours, stereo_bm;
  runOurDefaults(left_grey, right_grey, quality->disparity_range, &ours);
  runStereoBmDefaults(left_grey, right_grey, quality->disparity_range, &stereo_bm);
  Status s = evaluateDisparity(ours, scene.gt, scene.nonocc, kBadThreshold, &quality->ours);
  ASSERT_TRUE(s.ok()) << s.message();
  s = evaluateDisparity(stereo_bm, scene.gt, scene.nonocc, kBadThreshold, &quality->stereo_bm);
  ASSERT_TRUE(s.ok()) << s.message();
}

double median(std::vector<double> values) {
  std::sort(values.begin(), values.end());
  const size_t n = values.size();
  return n % 2 == 1 ? values[n / 2] : 0.5 * (values[n / 2 - 1] + values[n / 2]);
}

void printTable(const std::vector<SceneQuality>& scenes) {
  std::printf("\nbad = |d - gt| > %.1f px over nonocc among valid pixels; density = valid / nonocc\n",
              kBadThreshold);
  std::printf("%-8s %9s %5s | %8s %8s %8s | %8s %8s %8s\n", "scene", "size", "range",
              "ours bad", "density", "bad+miss", "BM bad", "density", "bad+miss");
  for (const SceneQuality& q : scenes) {
    const std::string size = std::to_string(q.size.width) + "x" + std::to_string(q.size.height);
    std::printf("%-8s %9s %5d | %7.2f%% %7.2f%% %7.2f%% | %7.2f%% %7.2f%% %7.2f%%\n",
                q.name.c_str(), size.c_str(), q.disparity_range, 100 * q.ours.bad_rate,
                100 * q.ours.density, 100 * q.ours.bad_or_missing_rate, 100 * q.stereo_bm.bad_rate,
                100 * q.stereo_bm.density, 100 * q.stereo_bm.bad_or_missing_rate);
  }
}

TEST(QualityTest, DefaultsAtLeastAsGoodAsStereoBmWithStereoImageProcDefaults) {
  std::vector<GroundTruthScene> scenes;
  const std::vector<std::string> names = testing_support::middleburyScenes();
  if (names.empty()) {
    std::printf("../shared/data/middlebury is absent: Middlebury scenes skipped\n");
  }
  for (const std::string& name : names) {
    GroundTruthScene scene;
    ASSERT_TRUE(testing_support::loadMiddleburyScene(name, &scene)) << name;
    scenes.push_back(scene);
  }
  GroundTruthScene aloe;
  if (testing_support::loadAloeScene(&aloe)) {
    scenes.push_back(aloe);
  } else {
    std::printf("opencv-doc's aloeL.jpg/aloeR.jpg/aloeGT.png are absent: Aloe skipped\n");
  }
  if (scenes.empty()) GTEST_SKIP() << "no ground-truth scene available (Middlebury, Aloe)";

  std::vector<SceneQuality> results(scenes.size());
  for (size_t i = 0; i < scenes.size(); ++i) {
    SCOPED_TRACE(scenes[i].name);
    ASSERT_NO_FATAL_FAILURE(evaluateScene(scenes[i], &results[i]));
    // The anchor must be a working StereoBM, or beating it would prove nothing.
    EXPECT_GT(results[i].stereo_bm.density, 0.2);
    EXPECT_LT(results[i].stereo_bm.bad_rate, 0.5);
    // Beyond the medians: each scene alone, so that the guarantee holds with any
    // subset of the scenes (Aloe alone where ../shared is absent).
    EXPECT_LE(results[i].ours.bad_rate, results[i].stereo_bm.bad_rate) << "bad-pixel rate worse than StereoBM's";
    EXPECT_GE(results[i].ours.density, results[i].stereo_bm.density) << "density below StereoBM's";
  }
  printTable(results);

  std::vector<double> ours_bad, bm_bad, ours_density, bm_density;
  for (const SceneQuality& q : results) {
    ours_bad.push_back(q.ours.bad_rate);
    bm_bad.push_back(q.stereo_bm.bad_rate);
    ours_density.push_back(q.ours.density);
    bm_density.push_back(q.stereo_bm.density);
  }
  std::printf("%-8s %15s | %7.2f%% %7.2f%% %8s | %7.2f%% %7.2f%%\n\n", "median", "",
              100 * median(ours_bad), 100 * median(ours_density), "", 100 * median(bm_bad),
              100 * median(bm_density));
  EXPECT_LE(median(ours_bad), median(bm_bad)) << "median bad-pixel rate worse than StereoBM's";
  EXPECT_GE(median(ours_density), median(bm_density)) << "median density below StereoBM's";
}

}  // namespace
}  // namespace embedded_stereo
