// dynamic_reconfigure configs (cfg/*.cfg) -> core options. The ONE place where parameter
// values become options: a new option is added here and in the .cfg file.
#pragma once

#include "embedded_stereo/ConfidenceFilterConfig.h"
#include "embedded_stereo/DisparityConfig.h"
#include "embedded_stereo/core/confidence_options.h"
#include "embedded_stereo/core/matcher_options.h"
#include "embedded_stereo/core/matching_evidence.h"
#include "embedded_stereo/core/status.h"

namespace embedded_stereo {

// Matcher options of the disparity nodelet's parameters, parsed (prefilter, subpixel, cost,
// aggregation names) and validated with core validate(); never adjusts a value. On error
// `options` is unchanged.
Status toMatcherOptions(const DisparityConfig& config, MatcherOptions* options);
// Optional evidence planes the disparity nodelet is asked to compute
// (evidence_small_window, evidence_texture).
EvidenceRequest toEvidenceRequest(const DisparityConfig& config);

// Confidence options of the confidence_filter nodelet's parameters, validated with core
// validate(). On error `options` is unchanged.
Status toConfidenceOptions(const ConfidenceFilterConfig& config, ConfidenceOptions* options);

}  // namespace embedded_stereo
