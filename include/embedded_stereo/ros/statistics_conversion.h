// ConfidenceStatistics (core) -> embedded_stereo/FrameStatistics message.
#pragma once

#include <string>

#include <std_msgs/Header.h>

#include "embedded_stereo/FrameStatistics.h"
#include "embedded_stereo/core/confidence_filter.h"

namespace embedded_stereo {

// Copies the counts and per-check rejections, valid_fraction = valid / pixels (0 for an empty
// image), the matching and filter times (ms) and the backend name.
void toFrameStatistics(const ConfidenceStatistics& statistics, const std_msgs::Header& header,
                       float matching_time_ms, float filter_time_ms, const std::string& backend,
                       FrameStatistics* message);

}  // namespace embedded_stereo
