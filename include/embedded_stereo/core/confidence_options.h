// Options of the confidence checks that decide which matched pixels to keep (thesis ch. 6),
// and of the fill strategy that replaces the rejected ones (thesis Figure 6-12).
#pragma once

#include <string>

#include "embedded_stereo/core/status.h"

namespace embedded_stereo {

// What replaces a pixel that has no disparity in the output (rejected or never matched).
// Fill sources are always measured (kept) pixels, never other filled pixels.
enum class FillStrategy {
  kInvalidate,       // leave it invalid (NaN); default
  kPrevious,         // the previous measured pixel to the left on the scanline (pixels before
                     // the first measured one of a row take that first one)
  kNearest,          // the Euclidean-nearest measured pixel in the image (exact distance
                     // transform, 2-D)
  kNearestDiagonal,  // the nearest measured pixel along the four diagonal rays (steps);
                     // on a tie the smaller disparity
  kWeighted,         // Gaussian-weighted mean of the measured pixels in a fill_window_size
                     // square (normalised convolution); left invalid if there are none
  kBackground,       // the smaller (farther) of the measured disparities bounding the gap on
                     // the scanline, left and right; one side if the gap touches the border
};

// Names used by parameters, YAML and flags: "invalidate", "previous", "nearest",
// "nearest_diagonal", "weighted", "background".
const char* toString(FillStrategy f);
// Parses one of the names above; anything else is an error listing them.
Status parseFillStrategy(const std::string& name, FillStrategy* out);

struct ConfidenceOptions {
  // Left-right consistency: keep a pixel only if the right view's best disparity at
  // x - d differs from d by at most left_right_max_diff pixels (0..64).
  bool left_right_check = true;
  int left_right_max_diff = 1;

  // Uniqueness: keep a pixel only if second_cost >= best_cost * (1 + uniqueness_ratio),
  // the second best taken outside best +-1. Ratio 0..10 (0.15 = StereoBM's 15 %), to the
  // nearest step of 1/4096 (UniquenessCheck: exact integer comparison, as the FPGA core has it). As in
  // StereoBM, a tie at cost 0 passes (its confidence score is 0; texture_check rejects it).
  // Default 0.2, not StereoBM's 0.15: with 0.15 the defaults beat StereoBM (stereo_image_proc's
  // defaults) on bad pixels on the four Middlebury scenes but not on Aloe (6.21 % against
  // 5.91 %); with 0.2 they beat it on bad pixels and density on all five (quality_test).
  bool uniqueness_check = true;
  double uniqueness_ratio = 0.2;

  // Minimum-SAD window thresholds (thesis 6.5.2): keep a pixel only if its best SAD, as the
  // mean absolute difference per window pixel (grey levels, so the same for any window size),
  // lies in [cost_low, cost_high]. 0 <= cost_low <= cost_high <= 65535. Thesis values for a
  // 7x7 window, 128 and 750, are 2.6 and 15.3 here (exactly 128/49 and 750/49).
  bool cost_threshold_check = false;
  double cost_low = 0.0;
  double cost_high = 255.0;

  // Multi-window distance (thesis 6.4.1): keep a pixel only if the integer disparity found
  // with a window 2 smaller (evidence small_window_disparity) differs from the best one by
  // at most multi_window_max_diff pixels (0..64). Needs window_size >= 5.
  bool multi_window_check = false;
  int multi_window_max_diff = 1;

  // Second-best match distance (thesis 6.5.1): keep a pixel only if the second-best match
  // (outside best +-1, so at least 2 away) lies at most second_best_max_distance pixels from
  // the best (0..1024). Pixels without a second candidate pass.
  bool second_best_check = false;
  int second_best_max_distance = 2;

  // Texture: keep a pixel only if the standard deviation of the left grey levels over the
  // matching window (evidence texture = variance) is at least texture_threshold grey levels
  // (levels of the input image: 0..255 for 8-bit input; 0..65535).
  bool texture_check = false;
  double texture_threshold = 2.0;

  // Speckle filter (as StereoBM/SGBM): remove 4-connected regions of kept pixels whose
  // neighbouring disparities differ by at most speckle_range pixels (0..1024; subpixel
  // values compared, the range rounded to 1/16 px) when the region has at most speckle_size
  // pixels (1..10000000).
  // Runs after the per-pixel checks and min_confidence. Units: StereoSGBM's speckleRange is
  // pixels as here (it multiplies by 16 internally); StereoBM passes its speckleRange
  // unscaled to the x16 disparity, so stereo_image_proc's BM speckle_range 4 is 0.25 here.
  bool speckle_check = false;
  int speckle_size = 100;
  double speckle_range = 2.0;

  // Keep only pixels whose combined confidence (see ConfidenceFilter) is >= min_confidence,
  // 0..1. 0 keeps every pixel that passed the checks.
  double min_confidence = 0.0;

  // Replacement of the pixels left invalid (FillStrategy), and the side of the square window
  // of the weighted fill, pixels, odd, 3..31.
  FillStrategy fill = FillStrategy::kInvalidate;
  int fill_window_size = 7;
};

// The one validation of ConfidenceOptions; names the field and range on error.
Status validate(const ConfidenceOptions& options);

}  // namespace embedded_stereo
