// Quality of the two shipped presets (config/dense.yaml, config/sparse.yaml) on the Middlebury
// scenes in ../shared/data (skipped when absent), against the anchors computed in the same run
// (issue 3, "Reproduce the thesis, then beat it"):
//  - dense (fill on): bad-pixel rate (|d - gt| > 1 px over nonocc, a pixel without disparity
//    counts as bad) <= 0.8 x that of StereoSGBM with the settings, on every scene;
//  - sparse (fill off): bad-pixel rate among valid pixels <= 0.5 x that of StereoBM with
//    stereo_image_proc's defaults, at a density >= StereoBM's, on every scene;
//  - dense on Tsukuba: thesis error count (|d - gt| >= 1 px over the 87696 pixels with known
//    ground truth, a pixel without disparity counted too) <= half of the thesis's best, 21663.
// Each anchor runs at two ranges, 64 (stereo_image_proc's default) and the range the evaluation
// tool gives it (SGBM: the scene range ceil(1.4 x max ground truth) + 1 rounded up to 16; StereoBM:
// that but at least stereo_image_proc's 64); the test holds the presets to the better result of
// the two (for StereoBM: the lower bad rate and the higher density). The presets themselves search
// 0..63 on every scene.
// Besides the targets, the levels the presets reach (docs/presets.md) are guarded with a small
// margin so that a later change cannot lose what was won unnoticed.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <opencv2/core.hpp>

#include "embedded_stereo/backends/cpu_backend.h"
#include "embedded_stereo/core/confidence_filter.h"
#include "embedded_stereo/core/evaluation/disparity_metrics.h"
#include "embedded_stereo/core/evaluation/stereo_bm_anchor.h"
#include "embedded_stereo/core/evaluation/stereo_sgbm_anchor.h"
#include "embedded_stereo/core/evaluation/thesis_error_totals.h"
#include "embedded_stereo/core/grey_image.h"
#include "../support/preset_options.h"
#include "../support/test_data.h"

namespace embedded_stereo {
namespace {

using testing_support::GroundTruthScene;
using testing_support::PresetOptions;

constexpr double kBadThreshold = 1.0;          // pixels (Middlebury v2 "bad 1.0")
constexpr double kDenseTargetFactor = 0.8;     // x SGBM's bad-or-missing rate
constexpr double kSparseTargetFactor = 0.5;    // x StereoBM's bad rate among valid pixels
constexpr int64_t kThesisBestTsukuba = 21663;  // thesis Table 6-3, best error after fill
constexpr int kTsukubaKnownPixels = 87696;     // thesis: Tsukuba pixels with known ground truth

// Levels reached by the presets (docs/presets.md), per scene, as fractions. The guard allows
// a relative margin of kLevelMargin on error rates and kDensityMargin (absolute) on density:
// enough for harmless changes (rounding, tie order), not for a lost check or fill.
struct ReachedLevels {
  const char* scene;
  double dense_bad_or_missing;
  double sparse_bad;
  double sparse_density;
};
constexpr ReachedLevels kReached[] = {
    {"tsukuba", 0.0603, 0.0215, 0.7914},
    {"venus", 0.0160, 0.0093, 0.8463},
    {"teddy", 0.1065, 0.0298, 0.7782},
    {"cones", 0.0591, 0.0134, 0.8358},
};
constexpr int64_t kReachedTsukubaThesisCount = 6703;
constexpr double kLevelMargin = 0.05;    // relative
constexpr double kDensityMargin = 0.005;  // absolute (0.5 percentage points)

struct SceneResult {
  std::string name;
  DisparityMetrics dense, sparse, sgbm, stereo_bm;
  int sgbm_range = 0, stereo_bm_range = 0;  // range of the anchor result held against
  ThesisErrorTotals dense_thesis;           // over every pixel with known ground truth
};

void loadPreset(const std::string& file, PresetOptions* preset) {
  const std::string path = testing_support::sourceDir() + "/config/" + file;
  const Status s = testing_support::loadPresetOptions(path, preset);
  ASSERT_TRUE(s.ok()) << s.message();
}

// The evaluation tool's SGBM range for a scene: ceil(1.4 x max gt) + 1, rounded up to 16.
int toolSgbmRange(const GroundTruthScene& scene) {
  const int range = static_cast<int>(std::ceil(1.4 * scene.max_disparity - 1e-9)) + 1;
  return (range + 15) / 16 * 16;
}

// The evaluation tool's StereoBM range: the same, but at least stereo_image_proc's 64.
int toolStereoBmRange(const GroundTruthScene& scene) {
  return std::max(64, toolSgbmRange(scene));
}

void evaluate(const cv::Mat& disparity, const GroundTruthScene& scene, DisparityMetrics* m) {
  const Status s = evaluateDisparity(disparity, scene.gt, scene.nonocc, kBadThreshold, m);
  ASSERT_TRUE(s.ok()) << s.message();
}

// The anchors at both ranges; keeps the result each target is held against.
void runAnchors(const GroundTruthScene& scene, const cv::Mat& left, const cv::Mat& right,
                SceneResult* result) {
  const int sgbm_ranges[2] = {64, toolSgbmRange(scene)};
  const int stereo_bm_ranges[2] = {64, toolStereoBmRange(scene)};
  for (int i = 0; i < 2; ++i) {
    const bool first = i == 0;
    cv::Mat disparity;
    StereoSgbmOptions sgbm_options;
    sgbm_options.disparity_range = sgbm_ranges[i];
    StereoSgbmAnchor sgbm;
    ASSERT_TRUE(sgbm.setOptions(sgbm_options).ok());
    Status s = sgbm.compute(left, right, &disparity);
    ASSERT_TRUE(s.ok()) << s.message();
    DisparityMetrics m;
    ASSERT_NO_FATAL_FAILURE(evaluate(disparity, scene, &m));
    if (first || m.bad_or_missing_rate < result->sgbm.bad_or_missing_rate) {
      result->sgbm = m;
      result->sgbm_range = sgbm_ranges[i];
    }

    StereoBmOptions bm_options;  // stereo_image_proc's defaults but the range
    bm_options.disparity_range = stereo_bm_ranges[i];
    StereoBmAnchor stereo_bm;
    ASSERT_TRUE(stereo_bm.setOptions(bm_options).ok());
    s = stereo_bm.compute(left, right, &disparity);
    ASSERT_TRUE(s.ok()) << s.message();
    ASSERT_NO_FATAL_FAILURE(evaluate(disparity, scene, &m));
    if (first) {
      result->stereo_bm = m;
      result->stereo_bm_range = stereo_bm_ranges[i];
    } else {
      if (m.bad_rate < result->stereo_bm.bad_rate) {
        result->stereo_bm.bad_rate = m.bad_rate;
        result->stereo_bm_range = stereo_bm_ranges[i];
      }
      result->stereo_bm.density = std::max(result->stereo_bm.density, m.density);
    }
  }
}

void evaluateScene(const GroundTruthScene& scene, const PresetOptions& dense,
                   const PresetOptions& sparse, SceneResult* result) {
  result->name = scene.name;
  // Grey as stereo_image_proc matches it (mono8 image_rect = OpenCV's BGR -> grey), for all.
  cv::Mat left, right;
  ASSERT_TRUE(toGrey(scene.left, PixelEncoding::kBgr8, &left, &left).ok());
  ASSERT_TRUE(toGrey(scene.right, PixelEncoding::kBgr8, &right, &right).ok());
  cv::Mat dense_disparity, sparse_disparity;
  ASSERT_TRUE(testing_support::runPreset(dense, left, right, &dense_disparity).ok());
  ASSERT_TRUE(testing_support::runPreset(sparse, left, right, &sparse_disparity).ok());
  ASSERT_NO_FATAL_FAILURE(evaluate(dense_disparity, scene, &result->dense));
  ASSERT_NO_FATAL_FAILURE(evaluate(sparse_disparity, scene, &result->sparse));
  const Status s =
      computeThesisErrorTotals(dense_disparity, scene.gt, cv::Mat(), &result->dense_thesis);
  ASSERT_TRUE(s.ok()) << s.message();
  ASSERT_NO_FATAL_FAILURE(runAnchors(scene, left, right, result));
}

void printTable(const std::vector<SceneResult>& results) {
  std::printf("\nbad = |d - gt| > %.0f px over nonocc; bad+miss counts pixels without disparity\n",
              kBadThreshold);
  std::printf("%-8s | %9s %9s %5s %6s | %8s %8s | %8s %8s %5s %6s %6s\n", "scene", "dense",
              "SGBM", "range", "ratio", "sparse", "density", "BM bad", "density", "range",
              "ratio", "dens x");
  std::printf("%-8s | %9s %9s %5s %6s | %8s %8s | %8s %8s %5s %6s %6s\n", "", "bad+miss",
              "bad+miss", "", "<=0.8", "bad", "", "", "", "", "<=0.5", ">=1");
  for (const SceneResult& r : results) {
    std::printf(
        "%-8s | %8.2f%% %8.2f%% %5d %6.3f | %7.2f%% %7.2f%% | %7.2f%% %7.2f%% %5d %6.3f %6.3f\n",
        r.name.c_str(), 100 * r.dense.bad_or_missing_rate, 100 * r.sgbm.bad_or_missing_rate,
        r.sgbm_range, r.dense.bad_or_missing_rate / r.sgbm.bad_or_missing_rate,
        100 * r.sparse.bad_rate, 100 * r.sparse.density, 100 * r.stereo_bm.bad_rate,
        100 * r.stereo_bm.density, r.stereo_bm_range, r.sparse.bad_rate / r.stereo_bm.bad_rate,
        r.sparse.density / r.stereo_bm.density);
  }
  for (const SceneResult& r : results) {
    if (r.name != "tsukuba") continue;
    std::printf("tsukuba dense, thesis counting: %lld errors + %lld without disparity of %lld "
                "pixels (thesis best 21663, target <= %lld)\n",
                static_cast<long long>(r.dense_thesis.count),
                static_cast<long long>(r.dense_thesis.missing),
                static_cast<long long>(r.dense_thesis.evaluated),
                static_cast<long long>(kThesisBestTsukuba / 2));
  }
  std::printf("\n");
}

const ReachedLevels* reachedLevels(const std::string& scene) {
  for (const ReachedLevels& l : kReached) {
    if (scene == l.scene) return &l;
  }
  return nullptr;
}

void checkScene(const SceneResult& r) {
  SCOPED_TRACE(r.name);
  // The anchors must work, or beating them proves nothing.
  EXPECT_GT(r.sgbm.density, 0.5);
  EXPECT_GT(r.stereo_bm.density, 0.5);
  EXPECT_LT(r.stereo_bm.bad_rate, 0.2);
  // The targets.
  EXPECT_LE(r.dense.bad_or_missing_rate, kDenseTargetFactor * r.sgbm.bad_or_missing_rate)
      << "dense preset misses 0.8 x SGBM";
  EXPECT_LE(r.sparse.bad_rate, kSparseTargetFactor * r.stereo_bm.bad_rate)
      << "sparse preset misses 0.5 x StereoBM's bad rate";
  EXPECT_GE(r.sparse.density, r.stereo_bm.density) << "sparse preset below StereoBM's density";
  // The levels reached.
  const ReachedLevels* reached = reachedLevels(r.name);
  if (reached == nullptr) return;
  EXPECT_LE(r.dense.bad_or_missing_rate, reached->dense_bad_or_missing * (1 + kLevelMargin));
  EXPECT_LE(r.sparse.bad_rate, reached->sparse_bad * (1 + kLevelMargin));
  EXPECT_GE(r.sparse.density, reached->sparse_density - kDensityMargin);
  EXPECT_GT(r.dense.density, 0.999) << "the dense preset leaves pixels without disparity";
}

TEST(PresetQualityTest, PresetsLoadAndValidate) {
  PresetOptions dense, sparse;
  ASSERT_NO_FATAL_FAILURE(loadPreset("dense.yaml", &dense));
  ASSERT_NO_FATAL_FAILURE(loadPreset("sparse.yaml", &sparse));
  EXPECT_NE(dense.confidence.fill, FillStrategy::kInvalidate) << "dense must fill";
  EXPECT_EQ(sparse.confidence.fill, FillStrategy::kInvalidate) << "sparse must not fill";
  EXPECT_EQ(dense.matcher.disparity_range, sparse.matcher.disparity_range);
}

TEST(PresetQualityTest, PresetsBeatTheAnchorsOnEveryMiddleburyScene) {
  const std::vector<std::string> names = testing_support::middleburyScenes();
  if (names.empty()) GTEST_SKIP() << "../shared/data/middlebury is absent: preset quality skipped";
  PresetOptions dense, sparse;
  ASSERT_NO_FATAL_FAILURE(loadPreset("dense.yaml", &dense));
  ASSERT_NO_FATAL_FAILURE(loadPreset("sparse.yaml", &sparse));

  std::vector<SceneResult> results;
  for (const std::string& name : names) {
    SCOPED_TRACE(name);
    GroundTruthScene scene;
    ASSERT_TRUE(testing_support::loadMiddleburyScene(name, &scene)) << name;
    ASSERT_LE(scene.max_disparity, maxDisparity(dense.matcher)) << "preset range too small";
    SceneResult result;
    ASSERT_NO_FATAL_FAILURE(evaluateScene(scene, dense, sparse, &result));
    results.push_back(result);
  }
  printTable(results);
  for (const SceneResult& r : results) checkScene(r);

  for (const SceneResult& r : results) {
    if (r.name != "tsukuba") continue;
    EXPECT_EQ(r.dense_thesis.evaluated, kTsukubaKnownPixels);
    const int64_t errors = r.dense_thesis.count + r.dense_thesis.missing;
    EXPECT_LE(2 * errors, kThesisBestTsukuba) << "Tsukuba error count above half the thesis's";
    EXPECT_LE(errors, static_cast<int64_t>(kReachedTsukubaThesisCount * (1 + kLevelMargin)));
  }
}

}  // namespace
}  // namespace embedded_stereo
