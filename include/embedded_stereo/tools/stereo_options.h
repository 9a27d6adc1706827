// Matching and confidence options by parameter name: the one table that maps the names used
// by config/*.yaml, the nodelets' parameters and stereo_match's flags to option fields.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "embedded_stereo/core/confidence_options.h"
#include "embedded_stereo/core/matcher_options.h"
#include "embedded_stereo/core/status.h"

namespace embedded_stereo {
namespace tools {

// Every option of one matching + filtering run.
struct StereoOptions {
  MatcherOptions matcher;
  ConfidenceOptions confidence;
};

// One named option. `name` is the parameter / YAML key (snake_case); the command-line flag is
// flagName(name). `set` parses text (a flag value or a YAML scalar) into the field and fails
// with "name: reason" on text of the wrong type; ranges are checked by validate() afterwards.
// `get` prints the field as `set` accepts it.
struct OptionField {
  std::string name;
  std::string help;
  std::function<Status(const std::string& text, StereoOptions* options)> set;
  std::function<std::string(const StereoOptions& options)> get;
};

// The table, in the order the usage text lists it. New options are added as rows here.
const std::vector<OptionField>& optionFields();
// The row called `name` (snake_case), or nullptr.
const OptionField* findOptionField(const std::string& name);
// "window_size" -> "window-size" (the flag, without the leading "--").
std::string flagName(const std::string& parameter_name);

// Other parameters of the nodelets that load the config YAML (disparity, confidence_filter):
// sync, queue, backend, evidence planes, diagnostics. A config YAML may carry them; the
// option parser accepts and ignores them.
const std::vector<std::string>& pipelineOnlyParameters();

// Sets one option from text; unknown names are an error.
Status setOption(const std::string& name, const std::string& text, StereoOptions* options);

// Applies a flat YAML map (key: scalar) to `options`: every key must be an option or a
// pipeline-only parameter. `source` names the text in error messages (a file name).
// A bare yes/no/on/off is refused (rosparam would load it as a boolean): quote it, e.g.
// subpixel: "off". An empty document changes nothing; a failing one changes nothing either.
Status applyOptionsYaml(const std::string& yaml_text, const std::string& source,
                        StereoOptions* options);
// Reads the file and applies it as above.
Status loadOptionsYamlFile(const std::string& path, StereoOptions* options);

// validate() of both parts.
Status validate(const StereoOptions& options);

// Plain winner-take-all SAD: the SAD cost over the window (at least 3x3), no prefilter, no
// subpixel, every confidence check, the min_confidence threshold and the fill off.
void setRawMatching(StereoOptions* options);

// All options as flat YAML, one "name: value" line each, in table order (a value that YAML
// 1.1 would read as a boolean, like off, is quoted).
std::string toYaml(const StereoOptions& options);

// Strict scalar parsing used by the table ("name" appears in the error message).
// Booleans: true/false (also True/False/TRUE/FALSE). Integers: decimal, whole text.
// Reals: decimal or exponent notation, finite.
Status parseBool(const std::string& name, const std::string& text, bool* out);
Status parseInt(const std::string& name, const std::string& text, int* out);
Status parseDouble(const std::string& name, const std::string& text, double* out);

}  // namespace tools
}  // namespace embedded_stereo
