#include "preset_options.h"

#include <functional>
#include <map>

#include <yaml-cpp/yaml.h>

#include "embedded_stereo/backends/cpu_backend.h"
#include "embedded_stereo/core/confidence_filter.h"

namespace embedded_stereo {
namespace testing_support {
namespace {

using Setter = std::function<Status(const YAML::Node&, PresetOptions*)>;

template <typename T>
Setter number(std::function<T*(PresetOptions*)> field) {
  return [field](const YAML::Node& node, PresetOptions* o) {
    *field(o) = node.as<T>();
    return Status::Ok();
  };
}

Setter named(std::function<Status(const std::string&, PresetOptions*)> parse) {
  return [parse](const YAML::Node& node, PresetOptions* o) {
    return parse(node.as<std::string>(), o);
  };
}

const std::map<std::string, Setter>& setters() {
  static const std::map<std::string, Setter> table = {
      {"window_size", number<int>([](PresetOptions* o) { return &o->matcher.window_size; })},
      {"min_disparity", number<int>([](PresetOptions* o) { return &o->matcher.min_disparity; })},
      {"disparity_range",
       number<int>([](PresetOptions* o) { return &o->matcher.disparity_range; })},
      {"prefilter", named([](const std::string& v, PresetOptions* o) {
         return parsePrefilter(v, &o->matcher.prefilter);
       })},
      {"prefilter_cap", number<int>([](PresetOptions* o) { return &o->matcher.prefilter_cap; })},
      {"subpixel", named([](const std::string& v, PresetOptions* o) {
         return parseSubpixel(v, &o->matcher.subpixel);
       })},
      {"threads", number<int>([](PresetOptions* o) { return &o->matcher.threads; })},
      {"cost", named([](const std::string& v, PresetOptions* o) {
         return parseMatchingCost(v, &o->matcher.cost);
       })},
      {"aggregation", named([](const std::string& v, PresetOptions* o) {
         return parseAggregation(v, &o->matcher.aggregation);
       })},
      {"census_width", number<int>([](PresetOptions* o) { return &o->matcher.census_width; })},
      {"census_height", number<int>([](PresetOptions* o) { return &o->matcher.census_height; })},
      {"sgm_p1", number<int>([](PresetOptions* o) { return &o->matcher.sgm_p1; })},
      {"sgm_p2", number<int>([](PresetOptions* o) { return &o->matcher.sgm_p2; })},
      {"sgm_p2_gradient",
       number<int>([](PresetOptions* o) { return &o->matcher.sgm_p2_gradient; })},
      {"left_right_check",
       number<bool>([](PresetOptions* o) { return &o->confidence.left_right_check; })},
      {"left_right_max_diff",
       number<int>([](PresetOptions* o) { return &o->confidence.left_right_max_diff; })},
      {"uniqueness_check",
       number<bool>([](PresetOptions* o) { return &o->confidence.uniqueness_check; })},
      {"uniqueness_ratio",
       number<double>([](PresetOptions* o) { return &o->confidence.uniqueness_ratio; })},
      {"cost_threshold_check",
       number<bool>([](PresetOptions* o) { return &o->confidence.cost_threshold_check; })},
      {"cost_low", number<double>([](PresetOptions* o) { return &o->confidence.cost_low; })},
      {"cost_high", number<double>([](PresetOptions* o) { return &o->confidence.cost_high; })},
      {"multi_window_check",
       number<bool>([](PresetOptions* o) { return &o->confidence.multi_window_check; })},
      {"multi_window_max_diff",
       number<int>([](PresetOptions* o) { return &o->confidence.multi_window_max_diff; })},
      {"second_best_check",
       number<bool>([](PresetOptions* o) { return &o->confidence.second_best_check; })},
      {"second_best_max_distance",
       number<int>([](PresetOptions* o) { return &o->confidence.second_best_max_distance; })},
      {"texture_check",
       number<bool>([](PresetOptions* o) { return &o->confidence.texture_check; })},
      {"texture_threshold",
       number<double>([](PresetOptions* o) { return &o->confidence.texture_threshold; })},
      {"speckle_check",
       number<bool>([](PresetOptions* o) { return &o->confidence.speckle_check; })},
      {"speckle_size", number<int>([](PresetOptions* o) { return &o->confidence.speckle_size; })},
      {"speckle_range",
       number<double>([](PresetOptions* o) { return &o->confidence.speckle_range; })},
      {"min_confidence",
       number<double>([](PresetOptions* o) { return &o->confidence.min_confidence; })},
      {"fill", named([](const std::string& v, PresetOptions* o) {
         return parseFillStrategy(v, &o->confidence.fill);
       })},
      {"fill_window_size",
       number<int>([](PresetOptions* o) { return &o->confidence.fill_window_size; })},
  };
  return table;
}

}  // namespace

Status loadPresetOptions(const std::string& path, PresetOptions* options) {
  if (options == nullptr) return Status::Error("loadPresetOptions: options must not be null");
  YAML::Node root;
  try {
    root = YAML::LoadFile(path);
  } catch (const YAML::Exception& e) {
    return Status::Error(path + ": " + e.what());
  }
  if (!root.IsMap()) return Status::Error(path + ": expected a map of option: value");
  PresetOptions loaded = *options;
  for (const auto& entry : root) {
    const std::string key = entry.first.as<std::string>();
    const auto setter = setters().find(key);
    if (setter == setters().end()) return Status::Error(path + ": unknown option '" + key + "'");
    try {
      const Status s = setter->second(entry.second, &loaded);
      if (!s.ok()) return Status::Error(path + ": " + key + ": " + s.message());
    } catch (const YAML::Exception& e) {
      return Status::Error(path + ": " + key + ": " + e.what());
    }
  }
  Status s = validate(loaded.matcher);
  if (s.ok()) s = validate(loaded.confidence);
  if (!s.ok()) return Status::Error(path + ": " + s.message());
  *options = loaded;
  return Status::Ok();
}

Status runPreset(const PresetOptions& preset, const cv::Mat& left, const cv::Mat& right, cv::Mat* disparity) {
  ConfidenceFilter filter;
  Status s = filter.setOptions(preset.confidence);
  if (!s.ok()) return s;
  CpuBackend backend;
  s = backend.configure(preset.matcher, filter.evidenceRequest());
  if (!s.ok()) return s;
  MatchingEvidence evidence;
  s = backend.compute(left, right, &evidence);
  if (!s.ok()) return s;
  cv::Mat confidence;
  ConfidenceStatistics statistics;
  return filter.apply(evidence, disparity, &confidence, &statistics);
}

}  // namespace testing_support
}  // namespace embedded_stereo
