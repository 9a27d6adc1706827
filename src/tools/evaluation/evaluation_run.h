// One configuration of the evaluation tool (our matcher with options, or an OpenCV anchor) and
// its run on one scene.
#pragma once

#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "embedded_stereo/core/confidence_filter.h"
#include "embedded_stereo/core/evaluation/evaluation_scene.h"
#include "embedded_stereo/core/matching_evidence.h"
#include "embedded_stereo/tools/stereo_options.h"

namespace embedded_stereo {
namespace tools {

// What computes the disparity.
enum class MatcherKind {
  kEmbeddedStereo,  // CpuBackend + ConfidenceFilter with `options`
  kOpenCvBm,        // StereoBM with stereo_image_proc's defaults (StereoBmAnchor)
  kOpenCvSgbm,      // StereoSGBM, the anchor settings (StereoSgbmAnchor)
  kRecorded,        // a disparity map computed elsewhere (bag, file): `recorded_disparity`
};

struct EvaluationConfiguration {
  std::string name;  // row label in the tables (letters, digits, '_', '-', '.')
  MatcherKind kind = MatcherKind::kEmbeddedStereo;
  StereoOptions options;
  // When true, min_disparity / disparity_range come from the scene (sceneDisparityRange());
  // false when a preset file sets them itself.
  bool scene_disparity_range = true;
  // kRecorded: CV_32FC1 pixel disparities (NaN invalid) of the scene's size.
  cv::Mat recorded_disparity;
};

// The configurations run when no --config is given: plain 7x7 SAD (the thesis's baseline),
// the package defaults, the thesis's best confidence method with nearest fill, and both
// OpenCV anchors (StereoBM with stereo_image_proc's defaults and at least the scene's range
// rounded up to 16; StereoSGBM with the scene's range rounded up to 16).
std::vector<EvaluationConfiguration> builtInConfigurations();

// A configuration from a YAML preset (keys as in config/*.yaml: option names of the
// stereo_options table), named after the file (without directory and extension).
Status loadConfigurationFile(const std::string& path, EvaluationConfiguration* configuration);

// Everything one run produced.
struct EvaluationRun {
  cv::Mat disparity;      // final output, CV_32FC1 pixels, NaN = invalid
  cv::Mat raw_disparity;  // our matcher: the winner-take-all map before the checks; anchors: empty
  cv::Mat confidence;     // CV_32FC1 in [0, 1] (anchors: 1 where valid, 0 elsewhere)
  cv::Mat filled;         // CV_8UC1, 255 where the output was filled (anchors: zeros)
  MatchingEvidence evidence;  // our matcher only (with small_window and texture planes)
  ConfidenceStatistics statistics;
  double milliseconds = 0.0;  // matching + filtering wall time
};

// Runs `configuration` on grey images with the given scene disparity range.
Status runConfiguration(const EvaluationConfiguration& configuration, const cv::Mat& left_grey,
                        const cv::Mat& right_grey, int scene_range, EvaluationRun* run);

// Applies confidence options to existing evidence (for per-method analysis): output
// disparity, confidence and filled mask as in EvaluationRun.
Status applyConfidence(const ConfidenceOptions& options, const MatchingEvidence& evidence,
                       cv::Mat* disparity, cv::Mat* confidence, cv::Mat* filled);

}  // namespace tools
}  // namespace embedded_stereo
