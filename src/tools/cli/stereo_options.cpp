// The option table of stereo_options.h and its flag / YAML parsing.
#include "embedded_stereo/tools/stereo_options.h"

#include <algorithm>
#include <cctype>
#include <cstdlib>
#include <fstream>
#include <sstream>

#include <yaml-cpp/yaml.h>

#include "embedded_stereo/tools/text_file.h"
#include "cli/yaml_document.h"

namespace embedded_stereo {
namespace tools {
namespace {

// Shortest decimal text that reads back as the same double.
std::string formatDouble(double value) {
  for (int precision = 6; precision <= 17; ++precision) {
    std::ostringstream s;
    s.precision(precision);
    s << value;
    if (std::strtod(s.str().c_str(), nullptr) == value) return s.str();
  }
  std::ostringstream s;
  s.precision(17);
  s << value;
  return s.str();
}

// Row factories. `access` is a generic lambda returning a reference to the field of a
// (const or mutable) StereoOptions.
template <typename Access>
OptionField intOption(const char* name, const char* help, Access access) {
  const std::string n = name;
  return {n, help,
          [n, access](const std::string& text, StereoOptions* o) {
            return parseInt(n, text, &access(*o));
          },
          [access](const StereoOptions& o) { return std::to_string(access(o)); }};
}

template <typename Access>
OptionField doubleOption(const char* name, const char* help, Access access) {
  const std::string n = name;
  return {n, help,
          [n, access](const std::string& text, StereoOptions* o) {
            return parseDouble(n, text, &access(*o));
          },
          [access](const StereoOptions& o) { return formatDouble(access(o)); }};
}

template <typename Access>
OptionField boolOption(const char* name, const char* help, Access access) {
  const std::string n = name;
  return {n, help,
          [n, access](const std::string& text, StereoOptions* o) {
            return parseBool(n, text, &access(*o));
          },
          [access](const StereoOptions& o) { return std::string(access(o) ? "true" : "false"); }};
}

// Enumerations parsed by the core's parse<Enum>() and printed by its toString().
template <typename Enum, typename Access>
OptionField enumOption(const char* name, const char* help, Status (*parse)(const std::string&, Enum*),
                       const char* (*print)(Enum), Access access) {
  const std::string n = name;
  return {n, help,
          [n, parse, access](const std::string& text, StereoOptions* o) {
            const Status s = parse(text, &access(*o));
            return s.ok() ? s : Status::Error(n + ": " + s.message());
          },
          [print, access](const StereoOptions& o) { return std::string(print(access(o))); }};
}

std::vector<OptionField> makeTable() {
  std::vector<OptionField> t;
  // ---- matcher (MatcherOptions) ----
  t.push_back(intOption("window_size",
                        "side of the square window, pixels (odd, 3..21; 1 with census or sgm)",
                        [](auto& o) -> auto& { return o.matcher.window_size; }));
  t.push_back(intOption("min_disparity", "smallest disparity searched, pixels (may be negative)",
                        [](auto& o) -> auto& { return o.matcher.min_disparity; }));
  t.push_back(intOption("disparity_range", "number of disparities searched (>= 1)",
                        [](auto& o) -> auto& { return o.matcher.disparity_range; }));
  t.push_back(enumOption<Prefilter>("prefilter", "none | gaussian | log | xsobel", &parsePrefilter,
                                    &toString, [](auto& o) -> auto& { return o.matcher.prefilter; }));
  t.push_back(intOption("prefilter_cap", "clamp of the xsobel prefilter, grey levels (1..63)",
                        [](auto& o) -> auto& { return o.matcher.prefilter_cap; }));
  t.push_back(enumOption<Subpixel>("subpixel", "off | equiangular | parabola", &parseSubpixel,
                                   &toString, [](auto& o) -> auto& { return o.matcher.subpixel; }));
  t.push_back(intOption("threads", "worker threads (0 = all cores, 1 = single thread)",
                        [](auto& o) -> auto& { return o.matcher.threads; }));
  t.push_back(enumOption<MatchingCost>("cost", "sad | census | census_sad", &parseMatchingCost,
                                       &toString, [](auto& o) -> auto& { return o.matcher.cost; }));
  t.push_back(enumOption<Aggregation>("aggregation", "window | sgm4 | sgm8", &parseAggregation,
                                      &toString,
                                      [](auto& o) -> auto& { return o.matcher.aggregation; }));
  t.push_back(intOption("census_width", "census window width, pixels (odd, 3..9; w x h <= 65)",
                        [](auto& o) -> auto& { return o.matcher.census_width; }));
  t.push_back(intOption("census_height", "census window height, pixels (odd, 3..9; w x h <= 65)",
                        [](auto& o) -> auto& { return o.matcher.census_height; }));
  t.push_back(intOption("sgm_p1", "semi-global penalty of a 1-pixel disparity step (0 <= p1 < p2)",
                        [](auto& o) -> auto& { return o.matcher.sgm_p1; }));
  t.push_back(intOption("sgm_p2", "semi-global penalty of a larger step (p1 < p2 <= 8191)",
                        [](auto& o) -> auto& { return o.matcher.sgm_p2; }));
  t.push_back(intOption("sgm_p2_gradient",
                        "grey-level step at which P2 halves, 0..255 (0 = fixed P2)",
                        [](auto& o) -> auto& { return o.matcher.sgm_p2_gradient; }));
  // ---- confidence checks (ConfidenceOptions) ----
  t.push_back(boolOption("left_right_check", "left-right consistency check (true | false)",
                         [](auto& o) -> auto& { return o.confidence.left_right_check; }));
  t.push_back(intOption("left_right_max_diff", "largest left-right difference kept, pixels (0..64)",
                        [](auto& o) -> auto& { return o.confidence.left_right_max_diff; }));
  t.push_back(boolOption("uniqueness_check", "uniqueness check (true | false)",
                         [](auto& o) -> auto& { return o.confidence.uniqueness_check; }));
  t.push_back(doubleOption("uniqueness_ratio", "second best must exceed best by this ratio (0..10)",
                           [](auto& o) -> auto& { return o.confidence.uniqueness_ratio; }));
  t.push_back(boolOption("cost_threshold_check", "minimum-SAD window thresholds (true | false)",
                         [](auto& o) -> auto& { return o.confidence.cost_threshold_check; }));
  t.push_back(doubleOption("cost_low", "lowest kept mean absolute difference per window pixel",
                           [](auto& o) -> auto& { return o.confidence.cost_low; }));
  t.push_back(doubleOption("cost_high", "highest kept mean absolute difference per window pixel",
                           [](auto& o) -> auto& { return o.confidence.cost_high; }));
  t.push_back(boolOption("multi_window_check", "multi-window distance check (true | false)",
                         [](auto& o) -> auto& { return o.confidence.multi_window_check; }));
  t.push_back(intOption("multi_window_max_diff", "largest small-window difference kept, pixels",
                        [](auto& o) -> auto& { return o.confidence.multi_window_max_diff; }));
  t.push_back(boolOption("second_best_check", "second-best match distance check (true | false)",
                         [](auto& o) -> auto& { return o.confidence.second_best_check; }));
  t.push_back(intOption("second_best_max_distance", "farthest second best kept, pixels",
                        [](auto& o) -> auto& { return o.confidence.second_best_max_distance; }));
  t.push_back(boolOption("texture_check", "texture check (true | false)",
                         [](auto& o) -> auto& { return o.confidence.texture_check; }));
  t.push_back(doubleOption("texture_threshold", "least window standard deviation, grey levels",
                           [](auto& o) -> auto& { return o.confidence.texture_threshold; }));
  t.push_back(boolOption("speckle_check", "speckle filter (true | false)",
                         [](auto& o) -> auto& { return o.confidence.speckle_check; }));
  t.push_back(intOption("speckle_size", "largest speckle region removed, pixels",
                        [](auto& o) -> auto& { return o.confidence.speckle_size; }));
  t.push_back(doubleOption("speckle_range", "disparity step inside a speckle region, pixels",
                           [](auto& o) -> auto& { return o.confidence.speckle_range; }));
  t.push_back(doubleOption("min_confidence", "least combined confidence kept (0..1)",
                           [](auto& o) -> auto& { return o.confidence.min_confidence; }));
  t.push_back(enumOption<FillStrategy>(
      "fill", "invalidate | previous | nearest | nearest_diagonal | weighted | background",
      &parseFillStrategy, &toString, [](auto& o) -> auto& { return o.confidence.fill; }));
  t.push_back(intOption("fill_window_size", "window of the weighted fill, pixels (odd, 3..31)",
                        [](auto& o) -> auto& { return o.confidence.fill_window_size; }));
  return t;
}

std::string trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t\r\n");
  if (b == std::string::npos) return "";
  const auto e = s.find_last_not_of(" \t\r\n");
  return s.substr(b, e - b + 1);
}

// Plain words that YAML 1.1 (rosparam's PyYAML) reads as booleans, apart from true/false.
bool isYaml11BooleanWord(std::string word) {
  for (char& c : word) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return word == "yes" || word == "no" || word == "on" || word == "off" || word == "y" ||
         word == "n";
}

}  // namespace

const std::vector<OptionField>& optionFields() {
  static const std::vector<OptionField> table = makeTable();
  return table;
}

const OptionField* findOptionField(const std::string& name) {
  for (const OptionField& f : optionFields()) {
    if (f.name == name) return &f;
  }
  return nullptr;
}

std::string flagName(const std::string& parameter_name) {
  std::string flag = parameter_name;
  std::replace(flag.begin(), flag.end(), '_', '-');
  return flag;
}

const std::vector<std::string>& pipelineOnlyParameters() {
  static const std::vector<std::string> names = {
      "approximate_sync", "queue_size", "sync_tolerance", "backend", "evidence_small_window",
      "evidence_texture", "diagnostic_min_rate", "diagnostic_max_rate"};
  return names;
}

Status setOption(const std::string& name, const std::string& text, StereoOptions* options) {
  const OptionField* field = findOptionField(name);
  if (!field) return Status::Error("unknown option '" + name + "'");
  return field->set(trim(text), options);
}

Status applyOptionsYaml(const std::string& yaml_text, const std::string& source,
                        StereoOptions* options) {
  YAML::Node root;
  const Status loaded = loadSingleYamlDocument(yaml_text, source, &root);
  if (!loaded.ok()) return loaded;
  if (root.IsNull()) return Status::Ok();
  if (!root.IsMap()) {
    return Status::Error(source + ": expected a flat map of 'parameter: value' lines");
  }
  // Parse into a copy so that a failing file leaves `options` untouched.
  StereoOptions parsed = *options;
  for (auto it = root.begin(); it != root.end(); ++it) {
    if (!it->first.IsScalar()) return Status::Error(source + ": keys must be plain names");
    const std::string key = it->first.Scalar();
    const bool pipeline_only =
        std::find(pipelineOnlyParameters().begin(), pipelineOnlyParameters().end(), key) !=
        pipelineOnlyParameters().end();
    const OptionField* field = findOptionField(key);
    if (!field && !pipeline_only) {
      std::string known;
      for (const OptionField& f : optionFields()) known += (known.empty() ? "" : ", ") + f.name;
      return Status::Error(source + ": unknown parameter '" + key + "' (known: " + known + ")");
    }
    if (!it->second.IsScalar()) {
      return Status::Error(source + ": " + key + ": expected a single value");
    }
    if (it->second.Tag() == "?" && isYaml11BooleanWord(it->second.Scalar())) {
      return Status::Error(source + ": " + key + ": rosparam reads a bare '" +
                           it->second.Scalar() + "' as a boolean (YAML 1.1); quote it: '\"" +
                           it->second.Scalar() + "\"'");
    }
    if (field) {
      const Status s = field->set(trim(it->second.Scalar()), &parsed);
      if (!s.ok()) return Status::Error(source + ": " + s.message());
    }
  }
  *options = parsed;
  return Status::Ok();
}

Status loadOptionsYamlFile(const std::string& path, StereoOptions* options) {
  std::string text;
  const Status s = readTextFile(path, "config file", &text);
  if (!s.ok()) return s;
  return applyOptionsYaml(text, path, options);
}

Status validate(const StereoOptions& options) {
  const Status m = validate(options.matcher);
  if (!m.ok()) return m;
  return validate(options.confidence);
}

void setRawMatching(StereoOptions* options) {
  options->matcher.cost = MatchingCost::kSad;
  options->matcher.aggregation = Aggregation::kWindow;
  options->matcher.window_size = std::max(3, options->matcher.window_size);  // SAD needs 3..21
  options->matcher.prefilter = Prefilter::kNone;
  options->matcher.subpixel = Subpixel::kOff;
  options->confidence.left_right_check = false;
  options->confidence.uniqueness_check = false;
  options->confidence.cost_threshold_check = false;
  options->confidence.multi_window_check = false;
  options->confidence.second_best_check = false;
  options->confidence.texture_check = false;
  options->confidence.speckle_check = false;
  options->confidence.min_confidence = 0.0;
  options->confidence.fill = FillStrategy::kInvalidate;
}

std::string toYaml(const StereoOptions& options) {
  std::string yaml;
  for (const OptionField& f : optionFields()) {
    const std::string value = f.get(options);
    yaml += f.name + ": " + (isYaml11BooleanWord(value) ? "\"" + value + "\"" : value) + "\n";
  }
  return yaml;
}

}  // namespace tools
}  // namespace embedded_stereo
