// The CPU backend: prefilter + SadMatcher (the software fallback, and the reference the FPGA
// backend must match bit for bit), or CostVolumeMatcher for census costs and semi-global
// aggregation.
#pragma once

#include "embedded_stereo/backends/stereo_backend.h"
#include "embedded_stereo/core/cost_volume_matcher.h"
#include "embedded_stereo/core/sad_matcher.h"

namespace embedded_stereo {

class CpuBackend : public StereoBackend {
 public:
  BackendCapabilities capabilities() const override;
  Status compute(const cv::Mat& left_grey, const cv::Mat& right_grey,
                 MatchingEvidence* evidence) override;

 protected:
  Status onConfigure(const MatcherOptions& options, const EvidenceRequest& request) override;

 private:
  SadMatcher matcher_;
  CostVolumeMatcher cost_volume_matcher_;
  cv::Mat left_filtered_, right_filtered_;
};

}  // namespace embedded_stereo
