// Matching beyond the thesis's SAD block matcher: census and SAD per-pixel costs, summed over a
// window or aggregated semi-globally (Hirschmueller 2008), for outdoor scenes. 16-bit
// saturating costs, SIMD through the SAD kernels' portable intrinsics and run-time dispatch,
// semi-global paths split over threads (path parallelism). Produces the same MatchingEvidence
// as SadMatcher, from the aggregated costs, so every confidence check, fill and tool works on it.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <memory>

#include <opencv2/core.hpp>

#include "embedded_stereo/core/matcher_options.h"
#include "embedded_stereo/core/matching_evidence.h"
#include "embedded_stereo/core/status.h"

namespace embedded_stereo {

// Most memory one frame's buffers may take (the row buffers of each pass or stripe and the
// stored volumes of 8 paths or of 4 paths on two threads: width x height x padded range x 2
// bytes each). 4 GiB holds 8 megapixels at 128 disparities with one stored volume.
constexpr size_t kMaxCostVolumeMemory = size_t{4} << 30;

// Matching rules, shared with the brute-force reference (computeReferenceCostVolumeEvidence):
//  - census code of a pixel: bit k for neighbour k of the census window (raster order, centre
//    skipped), set when the neighbour is darker than the centre; defined where the census
//    window lies inside the image. Census works on the unfiltered grey levels (CV_16UC1 compared
//    as 16-bit), SAD on the prefiltered ones (CV_16UC1 shifted right by 8 after filtering);
//  - pixel cost c(x, y, d): the Hamming distance of the codes of L(x, y) and R(x - d, y), or
//    |L'(x, y) - R'(x - d, y)|, or their sum (MatchingCost);
//  - window cost C(x, y, d): c summed over the window_size window centred on (x, y);
//  - candidate pixels: the window and the census window around them lie inside the image
//    (margins window_size / 2 + census radius); disparity d is searched at a candidate pixel when
//    x - d is a candidate column; C of a disparity not searched there is maxWindowCost(options);
//  - aggregation kWindow: S = C. kSgm4 / kSgm8: S = the sum over paths of
//      L_r(p, d) = C(p, d) + min(L_r(q, d), L_r(q, d -+ 1) + P1, min_k L_r(q, k) + P2') - min_k L_r(q, k)
//    over the candidate pixels, q = p - r the predecessor on path r (a path starts, L_r = C,
//    where q is not a candidate); d -+ 1 outside the searched range do not compete; P2' is
//    sgm_p2, or adapted to |grey(p) - grey(q)| (8-bit grey levels, see sgm_p2_gradient).
//    kSgm4's paths: r = (1, 0), (0, 1), (1, 1), (-1, 1) (x, y); kSgm8 adds their opposites;
//  - winner-take-all over the searched disparities as SadMatcher's rules, on S: best (ties: the
//    smallest d), second best outside best +-1, the right view at column x_r as the minimum of
//    S(x_r + d, y, d), subpixel from S at d -+ 1 when both are searched.
class CostVolumeMatcher {
 public:
  CostVolumeMatcher();
  ~CostVolumeMatcher();
  CostVolumeMatcher(const CostVolumeMatcher&) = delete;
  CostVolumeMatcher& operator=(const CostVolumeMatcher&) = delete;

  // Sets the options after validate(); on error the previous options stay.
  Status setOptions(const MatcherOptions& options);
  const MatcherOptions& options() const { return options_; }

  // Matches two grey images of the same size and type (CV_8UC1 or CV_16UC1), not prefiltered:
  // the matcher applies the options' prefilter for the SAD cost itself. Buffers are reused
  // between calls of the same geometry: no allocation per frame. Fails (with the reason) on
  // mismatched sizes or types, images too small for the windows, or a frame whose buffers would
  // take more than kMaxCostVolumeMemory.
  Status compute(const cv::Mat& left_grey, const cv::Mat& right_grey, MatchingEvidence* evidence);

  // Buffers of one frame geometry (opaque; defined in cost_volume_matcher.cpp).
  struct Workspace;

 private:
  MatcherOptions options_;
  std::array<uint16_t, 256> p2_of_gradient_{};  // P2' for each grey-level step (setOptions())
  std::unique_ptr<Workspace> workspace_;
};

// Plain brute-force reference of the same rules (every cost summed directly, each path followed
// pixel by pixel, no SIMD, no threads). Slow; tests check CostVolumeMatcher against it bit for bit.
Status computeReferenceCostVolumeEvidence(const cv::Mat& left_grey, const cv::Mat& right_grey,
                                          const MatcherOptions& options, MatchingEvidence* evidence);

// Census codes (bit k as above) of a CV_8UC1 or CV_16UC1 image, as CV_64FC1-sized cells read as
// uint64 (ptr<uint64_t>); 0 where the window leaves the image. The reference's and the tests' form.
void computeCensusCodes(const cv::Mat& grey, int census_width, int census_height, cv::Mat* codes);

// Candidate margins of the options (see above): window_size / 2 plus the census radius.
int costVolumeMarginX(const MatcherOptions& o);
int costVolumeMarginY(const MatcherOptions& o);

}  // namespace embedded_stereo
