// The confidence methods by name: for tables, the benchmark and tools that switch one
// method on at a time.
#pragma once

#include <string>
#include <vector>

#include "embedded_stereo/core/confidence_options.h"
#include "embedded_stereo/core/status.h"

namespace embedded_stereo {

// Every method, in the order the filter runs it: "cost_threshold", "texture", "uniqueness",
// "second_best", "multi_window", "left_right", "speckle". These are also the names in
// ConfidenceStatistics::rejected (plus "min_confidence").
const std::vector<std::string>& confidenceMethodNames();

// `base` with every method switched off except `method` (its parameters from `base`;
// min_confidence and fill as in `base`). An unknown name is an error listing the names.
Status onlyMethod(const std::string& method, const ConfidenceOptions& base, ConfidenceOptions* out);

// `base` with every method switched off (the filter's conversion cost alone).
ConfidenceOptions noMethods(const ConfidenceOptions& base);

// Timing one method (benchmark): on the same evidence, time ConfidenceFilter::apply() with
// onlyMethod(name, base) and with noMethods(base); the difference is the method's cost. A
// fill strategy: noMethods(base) with `fill` set, minus the same with kInvalidate (or with
// the checks that produce the holes, for realistic input). The evidence must carry the
// planes evidenceRequest() asks for.

}  // namespace embedded_stereo
