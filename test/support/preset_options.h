// Reads a config/*.yaml preset (flat keys named like the MatcherOptions / ConfidenceOptions
// fields, as config/default.yaml) into the core options, for tests that link only the core
// and backends (the tools' parser, loadOptionsYamlFile, lives in the tools library).
#pragma once

#include <string>

#include <opencv2/core.hpp>

#include "embedded_stereo/core/confidence_options.h"
#include "embedded_stereo/core/matcher_options.h"
#include "embedded_stereo/core/status.h"

namespace embedded_stereo {
namespace testing_support {

// Matcher and confidence options of one preset.
struct PresetOptions {
  MatcherOptions matcher;
  ConfidenceOptions confidence;
};

// Loads `path` over `options` (keys the file omits keep their value). Fails on an unreadable
// file, a key that names no option, or a value of the wrong type or name; the result is then
// validated with validate() for both option sets.
Status loadPresetOptions(const std::string& path, PresetOptions* options);

// Runs a preset on a grey pair as the pipeline does (CpuBackend, then the confidence filter):
// `disparity` is CV_32FC1 pixels, NaN where invalid.
Status runPreset(const PresetOptions& preset, const cv::Mat& left, const cv::Mat& right, cv::Mat* disparity);

}  // namespace testing_support
}  // namespace embedded_stereo
