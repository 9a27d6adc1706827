#include "embedded_stereo/ros/config_conversion.h"

namespace embedded_stereo {

Status toMatcherOptions(const DisparityConfig& config, MatcherOptions* options) {
  MatcherOptions parsed;
  parsed.window_size = config.window_size;
  parsed.min_disparity = config.min_disparity;
  parsed.disparity_range = config.disparity_range;
  Status status = parsePrefilter(config.prefilter, &parsed.prefilter);
  if (!status) return status;
  parsed.prefilter_cap = config.prefilter_cap;
  status = parseSubpixel(config.subpixel, &parsed.subpixel);
  if (!status) return status;
  parsed.threads = config.threads;
  status = parseMatchingCost(config.cost, &parsed.cost);
  if (!status) return status;
  status = parseAggregation(config.aggregation, &parsed.aggregation);
  if (!status) return status;
  parsed.census_width = config.census_width;
  parsed.census_height = config.census_height;
  parsed.sgm_p1 = config.sgm_p1;
  parsed.sgm_p2 = config.sgm_p2;
  parsed.sgm_p2_gradient = config.sgm_p2_gradient;
  status = validate(parsed);
  if (!status) return status;
  *options = parsed;
  return Status::Ok();
}

EvidenceRequest toEvidenceRequest(const DisparityConfig& config) {
  EvidenceRequest request;
  request.small_window = config.evidence_small_window;
  request.texture = config.evidence_texture;
  return request;
}

Status toConfidenceOptions(const ConfidenceFilterConfig& config, ConfidenceOptions* options) {
  ConfidenceOptions parsed;
  parsed.left_right_check = config.left_right_check;
  parsed.left_right_max_diff = config.left_right_max_diff;
  parsed.uniqueness_check = config.uniqueness_check;
  parsed.uniqueness_ratio = config.uniqueness_ratio;
  parsed.cost_threshold_check = config.cost_threshold_check;
  parsed.cost_low = config.cost_low;
  parsed.cost_high = config.cost_high;
  parsed.multi_window_check = config.multi_window_check;
  parsed.multi_window_max_diff = config.multi_window_max_diff;
  parsed.second_best_check = config.second_best_check;
  parsed.second_best_max_distance = config.second_best_max_distance;
  parsed.texture_check = config.texture_check;
  parsed.texture_threshold = config.texture_threshold;
  parsed.speckle_check = config.speckle_check;
  parsed.speckle_size = config.speckle_size;
  parsed.speckle_range = config.speckle_range;
  parsed.min_confidence = config.min_confidence;
  Status status = parseFillStrategy(config.fill, &parsed.fill);
  if (!status) return status;
  parsed.fill_window_size = config.fill_window_size;
  status = validate(parsed);
  if (!status) return status;
  *options = parsed;
  return Status::Ok();
}

}  // namespace embedded_stereo
