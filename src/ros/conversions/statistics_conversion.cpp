#include "embedded_stereo/ros/statistics_conversion.h"

namespace embedded_stereo {

void toFrameStatistics(const ConfidenceStatistics& statistics, const std_msgs::Header& header,
                       float matching_time_ms, float filter_time_ms, const std::string& backend,
                       FrameStatistics* message) {
  message->header = header;
  message->pixels = static_cast<uint32_t>(statistics.pixels);
  message->matched = static_cast<uint32_t>(statistics.matched);
  message->valid = static_cast<uint32_t>(statistics.valid);
  message->filled = static_cast<uint32_t>(statistics.filled);
  message->valid_fraction =
      statistics.pixels > 0 ? static_cast<float>(statistics.valid) / statistics.pixels : 0.0f;
  message->check_names.clear();
  message->rejected.clear();
  for (const auto& check : statistics.rejected) {
    message->check_names.push_back(check.first);
    message->rejected.push_back(static_cast<uint32_t>(check.second));
  }
  message->matching_time_ms = matching_time_ms;
  message->filter_time_ms = filter_time_ms;
  message->backend = backend;
}

}  // namespace embedded_stereo
