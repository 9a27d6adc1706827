#include "embedded_stereo/backends/cpu_backend.h"

#include "embedded_stereo/core/prefilter.h"

namespace embedded_stereo {

BackendCapabilities CpuBackend::capabilities() const {
  BackendCapabilities c;
  c.name = "cpu";
  c.min_window_size = 1;  // validate() allows 1 with a census cost or semi-global aggregation
  c.costs = {MatchingCost::kSad, MatchingCost::kCensus, MatchingCost::kCensusSad};
  c.aggregations = {Aggregation::kWindow, Aggregation::kSgm4, Aggregation::kSgm8};
  return c;
}

Status CpuBackend::onConfigure(const MatcherOptions& options, const EvidenceRequest& request) {
  if (!usesBlockMatcher(options)) return cost_volume_matcher_.setOptions(options);
  Status s = matcher_.setOptions(options);
  // Texture describes the scene, not the prefilter: compute() takes it from the unfiltered image.
  EvidenceRequest matcher_request = request;
  matcher_request.texture = false;
  if (s.ok()) matcher_.setRequest(matcher_request);
  return s;
}

Status CpuBackend::compute(const cv::Mat& left_grey, const cv::Mat& right_grey,
                           MatchingEvidence* evidence) {
  Status s = checkMatchingInput(left_grey, right_grey, options().window_size);
  if (!s.ok()) return s;
  // The matchers release the texture plane (they do not compute it): held here, it is refilled
  // in place below like every other plane of the evidence, without an allocation per frame.
  cv::Mat texture = request().texture ? evidence->texture : cv::Mat();
  if (usesBlockMatcher(options())) {
    // The filtered images are the inputs themselves without a prefilter, else views of the
    // buffers below: the buffers never alias an input (the caller may free it after the frame).
    const cv::Mat left = applyPrefilter(left_grey, options().prefilter, options().prefilter_cap,
                                        &left_filtered_);
    const cv::Mat right = applyPrefilter(right_grey, options().prefilter, options().prefilter_cap,
                                         &right_filtered_);
    s = matcher_.compute(left, right, evidence);
  } else {
    // Census and semi-global: the matcher prefilters (SAD) and transforms (census) itself.
    s = cost_volume_matcher_.compute(left_grey, right_grey, evidence);
  }
  if (!s.ok()) return s;
  // Texture describes the scene, not the prefilter: from the unfiltered image.
  if (request().texture) {
    evidence->texture = texture;
    computeWindowVariance(left_grey, options().window_size, &evidence->texture);
  }
  return Status::Ok();
}

}  // namespace embedded_stereo
