#include "embedded_stereo/core/confidence/confidence_methods.h"

namespace embedded_stereo {

const std::vector<std::string>& confidenceMethodNames() {
  static const std::vector<std::string> names = {"cost_threshold", "texture",      "uniqueness",
                                                 "second_best",    "multi_window", "left_right",
                                                 "speckle"};
  return names;
}

ConfidenceOptions noMethods(const ConfidenceOptions& base) {
  ConfidenceOptions o = base;
  o.cost_threshold_check = o.texture_check = o.uniqueness_check = o.second_best_check = false;
  o.multi_window_check = o.left_right_check = o.speckle_check = false;
  return o;
}

Status onlyMethod(const std::string& method, const ConfidenceOptions& base, ConfidenceOptions* out) {
  ConfidenceOptions o = noMethods(base);
  if (method == "cost_threshold") {
    o.cost_threshold_check = true;
  } else if (method == "texture") {
    o.texture_check = true;
  } else if (method == "uniqueness") {
    o.uniqueness_check = true;
  } else if (method == "second_best") {
    o.second_best_check = true;
  } else if (method == "multi_window") {
    o.multi_window_check = true;
  } else if (method == "left_right") {
    o.left_right_check = true;
  } else if (method == "speckle") {
    o.speckle_check = true;
  } else {
    std::string list;
    for (const std::string& name : confidenceMethodNames()) list += (list.empty() ? "" : ", ") + name;
    return Status::Error("confidence method '" + method + "' is unknown; use one of " + list);
  }
  *out = o;
  return Status::Ok();
}

}  // namespace embedded_stereo
