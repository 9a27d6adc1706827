// Evaluation of every configuration on one scene: metric rows per region, confidence
// analysis, sparsification curves, images and point clouds.
#pragma once

#include <string>
#include <utility>
#include <vector>

#include <opencv2/core.hpp>

#include "embedded_stereo/core/evaluation/difficulty_regions.h"
#include "embedded_stereo/core/evaluation/evaluation_scene.h"
#include "evaluation/evaluation_html.h"
#include "evaluation/evaluation_run.h"
#include "evaluation/evaluation_tables.h"

namespace embedded_stereo {
namespace tools {

// A loaded scene with its grey images, disparity range and evaluation regions.
struct PreparedScene {
  EvaluationScene scene;
  cv::Mat left_grey, right_grey;
  int disparity_range = 0;  // sceneDisparityRange()
  DifficultyRegions regions;
  // Named masks (CV_8UC1, 255 = evaluated): "known" (every pixel with known ground truth, the
  // thesis's "entire image"), "nonocc", "all", "disc", "discontinuities", "textureless",
  // "occluded", "combined".
  std::vector<std::pair<std::string, cv::Mat>> region_masks;
  const cv::Mat& region(const std::string& name) const;  // empty Mat if unknown
};

// Grey images, range and regions of a loaded scene (masks from the scene where present,
// otherwise computed: nonocc = known minus occluded, all = known).
Status prepareScene(EvaluationScene scene, PreparedScene* prepared);

// What to write besides the tables.
struct SceneOutputOptions {
  std::string directory;  // output folder (exists); images go to images/, PLY to ply/
  bool images = true;
  bool ply = true;
  double ply_focal = 0.0;    // pixels; 0 = the image width
  double ply_baseline = 1.0;  // unit of the points
  bool window_sweep = true;   // plain SAD, windows 3..21
};

// Runs every configuration on the scene and appends its rows to `tables` and its maps to
// `report`. A configuration that fails is reported on `log` and skipped; fails only if every
// configuration failed or an output cannot be written.
Status evaluateScene(const PreparedScene& scene,
                     const std::vector<EvaluationConfiguration>& configurations,
                     const SceneOutputOptions& output, EvaluationTables* tables,
                     ReportScene* report, std::ostream& log);

// Table 6-2 / 6-3 analysis of one confidence method on the evidence of a run: the method alone
// (`method_options`, fill ignored) marks low-confidence pixels of the raw map; then the same
// with nearest fill gives the post-fill totals. Over the pixels with known ground truth.
Status analyseConfidenceMethod(const PreparedScene& scene, const EvaluationRun& run,
                               const ConfidenceOptions& method_options, ConfidenceRow* row);

}  // namespace tools
}  // namespace embedded_stereo
