#include "embedded_stereo/backends/stereo_backend.h"

#include <algorithm>

namespace embedded_stereo {

std::string IgnoredSettings::describe(const StereoBackend& backend) const {
  if (names.empty()) return std::string();
  std::string list;
  for (const std::string& name : names) list += (list.empty() ? "'" : ", '") + name + "'";
  std::string takes;
  for (const std::string& name : backend.settingNames()) takes += (takes.empty() ? "" : ", ") + name;
  return "backend '" + backend.capabilities().name + "' takes no setting " + list + " (it takes " +
         (takes.empty() ? std::string("none") : takes) + "): ignored";
}

Status StereoBackend::initialize(const BackendSettings& settings, IgnoredSettings* ignored) {
  const std::vector<std::string> taken = settingNames();
  BackendSettings known;
  IgnoredSettings left_out;
  for (const auto& kv : settings) {
    if (std::find(taken.begin(), taken.end(), kv.first) != taken.end()) {
      known.insert(kv);
    } else {
      left_out.names.push_back(kv.first);
    }
  }
  if (ignored) *ignored = left_out;
  return onInitialize(known);
}

Status checkCapabilities(const MatcherOptions& o, const EvidenceRequest& request,
                         const BackendCapabilities& c) {
  const std::string who = "backend '" + c.name + "'";
  if (o.window_size < c.min_window_size || o.window_size > c.max_window_size) {
    return Status::Error(who + " supports windows " + std::to_string(c.min_window_size) + ".." +
                         std::to_string(c.max_window_size) + ", not " + std::to_string(o.window_size));
  }
  if (o.min_disparity < c.min_min_disparity) {
    return Status::Error(who + " needs min_disparity >= " + std::to_string(c.min_min_disparity));
  }
  if (maxDisparity(o) > c.max_disparity) {
    return Status::Error(who + " searches disparities up to " + std::to_string(c.max_disparity));
  }
  if (o.disparity_range > c.max_disparity_range) {
    return Status::Error(who + " searches at most " + std::to_string(c.max_disparity_range) +
                         " disparities");
  }
  if (std::find(c.prefilters.begin(), c.prefilters.end(), o.prefilter) == c.prefilters.end()) {
    return Status::Error(who + " has no prefilter '" + toString(o.prefilter) + "'");
  }
  if (std::find(c.subpixel.begin(), c.subpixel.end(), o.subpixel) == c.subpixel.end()) {
    return Status::Error(who + " has no subpixel mode '" + toString(o.subpixel) + "'");
  }
  const std::string limit = c.matching_limit.empty() ? std::string() : " (" + c.matching_limit + ")";
  if (std::find(c.costs.begin(), c.costs.end(), o.cost) == c.costs.end()) {
    return Status::Error(who + " has no matching cost '" + toString(o.cost) + "'" + limit);
  }
  if (std::find(c.aggregations.begin(), c.aggregations.end(), o.aggregation) == c.aggregations.end()) {
    return Status::Error(who + " has no aggregation '" + toString(o.aggregation) + "'" + limit);
  }
  if (request.small_window && !c.small_window) {
    return Status::Error(who + " cannot compute the small-window disparity");
  }
  if (request.texture && !c.texture) return Status::Error(who + " cannot compute texture");
  return Status::Ok();
}

Status checkEvidenceRequest(const MatcherOptions& options, const EvidenceRequest& request) {
  if (request.small_window && !usesBlockMatcher(options)) {
    return Status::Error("the multi-window check needs the SAD block matcher (cost sad, "
                         "aggregation window), not cost " + std::string(toString(options.cost)) +
                         " with aggregation " + toString(options.aggregation));
  }
  if (request.small_window && options.window_size < 5) {
    return Status::Error("the multi-window check needs window_size >= 5");
  }
  if (request.texture && options.window_size < 3) {
    return Status::Error("the texture check needs window_size >= 3: texture is the grey-level "
                         "variance over the matching window, 0 over one pixel, so it would "
                         "reject every pixel");
  }
  return Status::Ok();
}

EvidenceRequest possibleEvidence(const MatcherOptions& options) {
  EvidenceRequest small_window, texture, possible;
  small_window.small_window = true;
  texture.texture = true;
  possible.small_window = checkEvidenceRequest(options, small_window).ok();
  possible.texture = checkEvidenceRequest(options, texture).ok();
  return possible;
}

Status StereoBackend::configure(const MatcherOptions& options, const EvidenceRequest& request) {
  Status s = validate(options);
  if (!s.ok()) return s;
  s = checkCapabilities(options, request, capabilities());
  if (!s.ok()) return s;
  s = checkEvidenceRequest(options, request);
  if (!s.ok()) return s;
  s = onConfigure(options, request);
  if (!s.ok()) return s;
  options_ = options;
  request_ = request;
  return Status::Ok();
}

}  // namespace embedded_stereo
