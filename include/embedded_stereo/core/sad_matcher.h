// SAD block matcher of thesis chapter 5 on the CPU: running column and window sums
// (thesis eq. 5.2), integer costs, SIMD via OpenCV universal intrinsics with run-time dispatch,
// rows split over threads with cv::parallel_for_.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "embedded_stereo/core/matcher_options.h"
#include "embedded_stereo/core/matching_evidence.h"
#include "embedded_stereo/core/status.h"

namespace embedded_stereo {

// Matching rules, shared with the brute-force reference and any other backend:
//  - cost(x, y, d) = sum over the window centred on (x, y) of |L(x+i, y+j) - R(x+i-d, y+j)|;
//  - a left pixel is a candidate only if its whole window lies inside the image;
//  - disparity d is searched for it only if the right window (centre x - d) lies inside too;
//    pixels with no such d are invalid;
//  - best = minimum cost, ties to the smallest d; second = minimum outside best +-1, ties to
//    the smallest d; right view: for right column x_r, minimum of cost(x_r + d, y, d) over d,
//    ties to the smallest d.
class SadMatcher {
 public:
  SadMatcher();
  ~SadMatcher();
  SadMatcher(const SadMatcher&) = delete;
  SadMatcher& operator=(const SadMatcher&) = delete;

  // Sets the options after validate(); on error the previous options stay.
  Status setOptions(const MatcherOptions& options);
  const MatcherOptions& options() const { return options_; }
  // Which optional planes to compute (small_window_disparity needs window_size >= 5).
  void setRequest(const EvidenceRequest& request) { request_ = request; }

  // Matches two grey images of the same size and type (CV_8UC1 or CV_16UC1), already
  // prefiltered. Buffers are reused between calls of the same size: no allocation per frame.
  // Fails (with the reason) on mismatched sizes or types, or images smaller than the window.
  Status compute(const cv::Mat& left, const cv::Mat& right, MatchingEvidence* evidence);

  // Name of the SIMD kernel chosen at run time ("avx2", "baseline" on x86-64, "neon" on aarch64).
  static const char* simdName();
  // Kernels usable on this CPU (the baseline build, "baseline" or "neon", always first).
  static std::vector<std::string> availableSimd();
  // Forces a kernel for the whole process (tests, benchmarks); "" restores the automatic choice.
  // Not thread-safe: call before matching starts.
  static Status forceSimd(const std::string& name);

  // Buffers of one matching pass (opaque; defined in sad_matcher.cpp).
  struct Workspace;

 private:
  MatcherOptions options_;
  EvidenceRequest request_;
  std::unique_ptr<Workspace> workspace_;
};

// Plain brute-force reference of the same rules (each window summed directly, no SIMD, no
// threads). Slow; used by tests to check SadMatcher and other backends bit for bit. The
// texture plane is computed by computeWindowVariance() in both.
Status computeReferenceEvidence(const cv::Mat& left, const cv::Mat& right,
                                const MatcherOptions& options, const EvidenceRequest& request,
                                MatchingEvidence* evidence);

// Variance of grey levels over the window centred on each pixel (CV_32FC1, NaN where the
// window leaves the image). Input CV_8UC1 or CV_16UC1.
void computeWindowVariance(const cv::Mat& grey, int window_size, cv::Mat* variance);

// Checks left/right images for matching: same size and type, CV_8UC1 or CV_16UC1, at least
// window_size in each dimension.
Status checkMatchingInput(const cv::Mat& left, const cv::Mat& right, int window_size);

}  // namespace embedded_stereo
