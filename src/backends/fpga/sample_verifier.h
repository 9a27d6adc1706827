// The host's check of a device it does not trust: a few hundred pseudo-random pixels of every
// frame the device matched, recomputed here from the same grey images with the matching rules
// of SadMatcher (embedded_stereo/core/sad_matcher.h: SAD over the window of the prefiltered
// images, best with ties to the smallest d, second best outside best +-1, the right view at
// the same column, subpixel from the costs at best -+ 1) and compared with the evidence the
// device's results became. Its own implementation (a pixel's whole cost curve at a time, as
// neither the device nor the CPU matcher computes it), so that a wrong core and a wrong
// decoding both show.
//
// A frame wrong in a fraction p of its pixels passes n samples with probability (1 - p)^n:
// for p = 1 %, 0.99^256 = 7.6 %, 0.99^512 = 0.58 %, 0.99^1024 = 0.003 %.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "embedded_stereo/core/matcher_options.h"
#include "embedded_stereo/core/matching_evidence.h"
#include "fpga_driver.h"

namespace embedded_stereo {
namespace fpga {

class SampleVerifier {
 public:
  // Recomputes `pixels` pixels of the 8-bit grey `left` and `right` (not prefiltered), drawn
  // from `seed` among the pixels whose window lies inside the image, and compares the evidence
  // planes the device fills (best and second-best disparity and cost, right view, disparity).
  // Returns how many differ; `reason` describes the first. Options as the device ran them
  // (SAD over the window, prefilter none or x-Sobel). No allocation once sized.
  int verify(const cv::Mat& left, const cv::Mat& right, const MatcherOptions& options,
             const MatchingEvidence& evidence, uint32_t seed, int pixels, std::string* reason);

  // The same for the compact mode: the disparity after `checks` (CV_16SC1, the device's words)
  // against the pixel recomputed and checked here (the left-right check from the right view
  // recomputed at x - d). `rows`: the pixels drawn from those rows only (a block of a pair
  // matched in place, whose images the host holds only around them: the window's rows and
  // the prefilter's row above and below).
  int verifyCompact(const cv::Mat& left, const cv::Mat& right, const MatcherOptions& options,
                    const CompactChecks& checks, const cv::Mat& disparity, uint32_t seed, int pixels,
                    std::string* reason, const cv::Range& rows = cv::Range::all());

 private:
  // A pixel recomputed: its evidence as the planes hold it.
  struct Pixel {
    int16_t best, second, right, disparity;
    Cost best_cost, second_cost;
  };
  Pixel recompute(const cv::Mat& left, const cv::Mat& right, const MatcherOptions& o, int x, int y);

  // The prefiltered window rows of one image over a span of columns (0 outside the image).
  void fillPatch(const cv::Mat& grey, const MatcherOptions& o, int y, int first_column, int columns,
                 std::vector<uint16_t>* patch);

  std::vector<uint16_t> left_patch_, right_patch_;
  std::vector<uint16_t> left_costs_, reversed_costs_, right_costs_;
};

}  // namespace fpga
}  // namespace embedded_stereo
