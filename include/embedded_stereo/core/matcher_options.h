// Options of the SAD block matcher (thesis chapter 5) and their single validation function.
#pragma once

#include <string>

#include "embedded_stereo/core/status.h"

namespace embedded_stereo {

// Image prefilter applied to both images before matching (thesis 3, 5.2).
// The default is kSobelX. The thesis recommends kNone over the two filters it tested (LoG and
// Gaussian, Table 5-1), and among those three it is right; it never tried StereoBM's x-Sobel.
// With the default checks, x-Sobel cuts the median bad-pixel rate over the Middlebury scenes
// and Aloe from 6.6 % to 3.7 % at higher density, which is what lets the defaults beat
// stereo_image_proc (test/core/quality_test.cpp).
enum class Prefilter {
  kNone,       // grey levels as they are (the thesis's choice; the tests' "raw" SAD)
  kGaussian,   // 5x5 Gaussian, sigma = 1 (binomial 1 4 6 4 1, integer, rounded)
  kLoG,        // 5x5 Laplacian of Gaussian of thesis Figure 5-1, scaled and offset
  kSobelX,     // x-Sobel clamped to +-prefilter_cap and offset, as OpenCV StereoBM does (default)
};

// Subpixel refinement of the integer winner from the costs at d-1, d, d+1.
enum class Subpixel {
  kOff,          // integer disparities
  kEquiangular,  // equiangular (V-shaped) fit; best for SAD
  kParabola,     // parabola fit
};

// Per-pixel matching cost. kSad is the thesis's; the census transform (Zabih and Woodfill 1994)
// compares each pixel with its neighbours and so is blind to brightness and gain differences
// between the cameras, which is what outdoor scenes need.
enum class MatchingCost {
  kSad,        // |L - R| of the prefiltered images
  kCensus,     // Hamming distance of the census codes of the unfiltered images
  kCensusSad,  // the sum of both (the prefilter's cap sets the SAD term's weight)
};

// How the per-pixel costs are aggregated before winner-take-all.
enum class Aggregation {
  kWindow,  // summed over the square window (block matching; the thesis's SAD path)
  kSgm4,    // semi-global (Hirschmueller 2008) over 4 paths in one streaming pass: left to
            // right, top down and the two downward diagonals (the variant FPGAs use)
  kSgm8,    // semi-global over 8 paths (the 4 and their opposites; a second, backward pass)
};

// Names used by parameters, YAML and command-line flags ("none", "gaussian", "log", "xsobel";
// "off", "equiangular", "parabola"; "sad", "census", "census_sad"; "window", "sgm4", "sgm8").
const char* toString(Prefilter p);
const char* toString(Subpixel s);
const char* toString(MatchingCost c);
const char* toString(Aggregation a);
Status parsePrefilter(const std::string& name, Prefilter* out);
Status parseSubpixel(const std::string& name, Subpixel* out);
Status parseMatchingCost(const std::string& name, MatchingCost* out);
Status parseAggregation(const std::string& name, Aggregation* out);

struct MatcherOptions {
  // Side of the square window the per-pixel costs are summed over, pixels. Odd, 3..21; 1 (no
  // window: each pixel's own cost) is allowed with a census cost or semi-global aggregation.
  int window_size = 9;
  // Smallest disparity searched, pixels. Any integer in [-1024, 1024]; may be negative.
  int min_disparity = 0;
  // Number of disparities searched, >= 1 (any count, not only multiples of 16), <= 1024.
  // Searched disparities are min_disparity .. min_disparity + disparity_range - 1.
  int disparity_range = 64;
  // Prefilter on both images.
  Prefilter prefilter = Prefilter::kSobelX;
  // Clamp of the x-Sobel prefilter response, grey levels, 1..63 (StereoBM's prefilter_cap).
  int prefilter_cap = 31;
  // Subpixel refinement of the output disparity.
  Subpixel subpixel = Subpixel::kEquiangular;
  // Worker threads for cv::parallel_for_; 0 = OpenCV's default (all cores), 1 = single thread.
  int threads = 0;

  // Per-pixel cost and its aggregation. The defaults (SAD over the window) are the thesis's
  // block matcher; any other choice runs the cost-volume matcher (cost_volume_matcher.h).
  MatchingCost cost = MatchingCost::kSad;
  Aggregation aggregation = Aggregation::kWindow;
  // Census window, pixels: odd, 3..9 each, at most 65 pixels (a 64-bit code: 9x7 or 7x9).
  int census_width = 9;
  int census_height = 7;
  // Semi-global penalties, in cost units: P1 for a disparity change of one pixel between
  // neighbours on a path, P2 for a larger jump. 0 <= P1 < P2 <= 8191.
  int sgm_p1 = 8;
  int sgm_p2 = 96;
  // P2 adapted to the image gradient: P2' = max(P1, P2 * g / (g + |I(p) - I(p - r)|)) with
  // g = sgm_p2_gradient grey levels (P2 halves at a step of g), so that disparity jumps come
  // cheaper at intensity edges. 0 = fixed P2. 0..255.
  int sgm_p2_gradient = 0;
};

// The one validation of MatcherOptions used by nodelets, tools and tests. Returns an error
// naming the offending field and the valid range; never adjusts a value.
Status validate(const MatcherOptions& options);

// True when the options are the thesis's SAD block matcher (SadMatcher), false when they need the
// cost-volume matcher (a census cost or semi-global aggregation).
inline bool usesBlockMatcher(const MatcherOptions& o) {
  return o.cost == MatchingCost::kSad && o.aggregation == Aggregation::kWindow;
}

// Largest per-pixel cost of the options: census bits (census_width * census_height - 1), the
// prefiltered images' range for SAD (2 * prefilter_cap after xsobel, else 255), or both summed.
int maxPixelCost(const MatcherOptions& o);
// Largest cost summed over the window: maxPixelCost * window_size^2. Also the cost the
// cost-volume matcher gives a disparity that is not searched at a pixel.
int maxWindowCost(const MatcherOptions& o);
// Number of semi-global paths (0 for window aggregation).
int sgmPaths(const MatcherOptions& o);

// Largest disparity searched.
inline int maxDisparity(const MatcherOptions& o) { return o.min_disparity + o.disparity_range - 1; }

}  // namespace embedded_stereo
