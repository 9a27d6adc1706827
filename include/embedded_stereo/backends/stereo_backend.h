// The interface every matching backend implements (CPU now, FPGA later), so nodelets and tools
// never depend on which one runs. Plugins derive from StereoBackend and are loaded with
// pluginlib (base class "embedded_stereo::StereoBackend").
#pragma once

#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "embedded_stereo/core/matcher_options.h"
#include "embedded_stereo/core/matching_evidence.h"
#include "embedded_stereo/core/status.h"

namespace embedded_stereo {

// What a backend can do; configure() refuses options outside it.
struct BackendCapabilities {
  std::string name;                 // e.g. "cpu"
  int min_window_size = 3;          // odd, pixels
  int max_window_size = 21;         // odd, pixels
  int min_min_disparity = -1024;    // pixels
  int max_disparity = 1024;         // largest searchable disparity, pixels
  int max_disparity_range = 1024;   // disparities searched per pixel
  int max_width = 1 << 14;          // pixels
  int max_height = 1 << 14;         // pixels
  bool mono16 = true;               // accepts CV_16UC1 grey
  bool small_window = true;         // can produce small_window_disparity
  bool texture = true;              // can produce texture
  std::vector<Prefilter> prefilters{Prefilter::kNone, Prefilter::kGaussian, Prefilter::kLoG,
                                    Prefilter::kSobelX};
  std::vector<Subpixel> subpixel{Subpixel::kOff, Subpixel::kEquiangular, Subpixel::kParabola};
};

class StereoBackend {
 public:
  StereoBackend() = default;
  virtual ~StereoBackend() = default;
  StereoBackend(const StereoBackend&) = delete;
  StereoBackend& operator=(const StereoBackend&) = delete;

  virtual BackendCapabilities capabilities() const = 0;

  // Validates the options (validate() plus the capabilities) and applies them; on error the
  // backend keeps its previous configuration.
  Status configure(const MatcherOptions& options, const EvidenceRequest& request = {});

  // Matches grey images (CV_8UC1 or CV_16UC1, same size; not yet prefiltered: the backend
  // applies the configured prefilter) into `evidence`. Fails with the reason, never throws.
  virtual Status compute(const cv::Mat& left_grey, const cv::Mat& right_grey,
                         MatchingEvidence* evidence) = 0;

  const MatcherOptions& options() const { return options_; }
  const EvidenceRequest& request() const { return request_; }

 protected:
  // Called by configure() after validation against the capabilities.
  virtual Status onConfigure(const MatcherOptions& options, const EvidenceRequest& request) = 0;

 private:
  MatcherOptions options_;
  EvidenceRequest request_;
};

// Checks options against capabilities (after validate()).
Status checkCapabilities(const MatcherOptions& options, const EvidenceRequest& request,
                         const BackendCapabilities& capabilities);

}  // namespace embedded_stereo
