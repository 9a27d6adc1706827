#include "embedded_stereo/core/evaluation/confidence_scores.h"

#include <cmath>
#include <cstdlib>
#include <limits>

namespace embedded_stereo {

const std::vector<std::string>& confidenceScoreNames() {
  static const std::vector<std::string> names{"cost",       "uniqueness",   "second_best_distance",
                                              "left_right", "multi_window", "texture"};
  return names;
}

Status computeConfidenceScore(const MatchingEvidence& e, const std::string& name, cv::Mat* score) {
  const cv::Size size = e.best_disparity.size();
  if (e.best_disparity.empty()) return Status::Error("confidence score: empty evidence");
  const bool known = name == "cost" || name == "uniqueness" || name == "second_best_distance" ||
                     name == "left_right" || name == "multi_window" || name == "texture";
  if (!known) return Status::Error("unknown confidence score '" + name + "'");
  if (name == "multi_window" && e.small_window_disparity.size() != size) {
    return Status::Error("confidence score multi_window needs the small_window evidence plane");
  }
  if (name == "texture" && e.texture.size() != size) {
    return Status::Error("confidence score texture needs the texture evidence plane");
  }
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const double window_pixels = std::max(1, e.window_size * e.window_size);
  score->create(size, CV_32FC1);
  for (int y = 0; y < size.height; ++y) {
    const int16_t* best = e.best_disparity.ptr<int16_t>(y);
    const int32_t* cost = e.best_cost.ptr<int32_t>(y);
    float* out = score->ptr<float>(y);
    for (int x = 0; x < size.width; ++x) {
      out[x] = nan;
      if (best[x] == kInvalidDisparity16) continue;
      if (name == "cost") {
        out[x] = static_cast<float>(-cost[x] / window_pixels);
      } else if (name == "uniqueness") {
        const int32_t second = e.second_cost.at<int32_t>(y, x);
        if (second == kMaxCost) {
          out[x] = std::numeric_limits<float>::max();  // no rival at all
        } else {
          out[x] = static_cast<float>(second - cost[x]) / std::max<int32_t>(cost[x], 1);
        }
      } else if (name == "second_best_distance") {
        const int16_t second = e.second_disparity.at<int16_t>(y, x);
        out[x] = second == kInvalidDisparity16 ? 0.0f : -std::abs(second - best[x]);
      } else if (name == "left_right") {
        const int xr = x - best[x];
        if (xr < 0 || xr >= size.width) continue;
        const int16_t back = e.right_disparity.at<int16_t>(y, xr);
        if (back != kInvalidDisparity16) out[x] = -std::abs(back - best[x]);
      } else if (name == "multi_window") {
        const int16_t small = e.small_window_disparity.at<int16_t>(y, x);
        if (small != kInvalidDisparity16) out[x] = -std::abs(small - best[x]);
      } else {  // texture
        out[x] = e.texture.at<float>(y, x);
      }
    }
  }
  return Status::Ok();
}

}  // namespace embedded_stereo
