// Reading the one YAML document of a config or calibration file with yaml-cpp, safely.
#pragma once

#include <string>

#include <yaml-cpp/yaml.h>

#include "embedded_stereo/core/status.h"

namespace embedded_stereo {
namespace tools {

// Parses `text` (named `source` in messages) as exactly one YAML document into `root`.
// Empty text or text of comments only gives a null `root`. More than one document ("---"
// separated) is refused, and so is text yaml-cpp cannot read, including the inputs on which
// Debian's yaml-cpp 0.7 makes no progress: YAML::LoadAll(",\n") loops allocating until the
// process runs out of memory, and YAML::Load() reads it as an empty document.
Status loadSingleYamlDocument(const std::string& text, const std::string& source, YAML::Node* root);

}  // namespace tools
}  // namespace embedded_stereo
