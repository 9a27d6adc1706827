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

// Names used by parameters, YAML and command-line flags ("none", "gaussian", "log", "xsobel";
// "off", "equiangular", "parabola").
const char* toString(Prefilter p);
const char* toString(Subpixel s);
Status parsePrefilter(const std::string& name, Prefilter* out);
Status parseSubpixel(const std::string& name, Subpixel* out);

struct MatcherOptions {
  // Side of the square SAD window, pixels. Odd, 3..21.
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
};

// The one validation of MatcherOptions used by nodelets, tools and tests. Returns an error
// naming the offending field and the valid range; never adjusts a value.
Status validate(const MatcherOptions& options);

// Largest disparity searched.
inline int maxDisparity(const MatcherOptions& o) { return o.min_disparity + o.disparity_range - 1; }

}  // namespace embedded_stereo
