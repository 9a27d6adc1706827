// Continuous per-pixel scores of the confidence methods (higher = more trusted), computed from
// the matching evidence, to rank pixels for sparsification curves and error profiles.
#pragma once

#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "embedded_stereo/core/matching_evidence.h"
#include "embedded_stereo/core/status.h"

namespace embedded_stereo {

// The scored measures:
//  - "cost": minus the best SAD per window pixel (mean absolute difference, grey levels);
//  - "uniqueness": (second_cost - best_cost) / best_cost, the margin of the uniqueness ratio;
//  - "second_best_distance": minus |second_disparity - best_disparity|, pixels (thesis 6.5.1);
//  - "left_right": minus the left-right offset |d - right_disparity(x - d)|, pixels (6.4.2);
//  - "multi_window": minus |best_disparity - small_window_disparity|, pixels (6.4.1; needs
//    the small_window plane);
//  - "texture": the window variance of the left grey levels (needs the texture plane).
const std::vector<std::string>& confidenceScoreNames();

// Score plane (CV_32FC1, NaN where the evidence has no disparity or the needed plane is
// missing there). Fails for an unknown name or when the needed plane is absent.
Status computeConfidenceScore(const MatchingEvidence& evidence, const std::string& name,
                              cv::Mat* score);

}  // namespace embedded_stereo
