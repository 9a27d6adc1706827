// Prefilters of thesis chapters 3 and 5.2, integer arithmetic as an FPGA would use.
#pragma once

#include <opencv2/core.hpp>

#include "embedded_stereo/core/matcher_options.h"

namespace embedded_stereo {

// Applies the prefilter to a grey image (CV_8UC1 or CV_16UC1) into `out` (same type; reused
// when already allocated). kNone copies nothing: `out` becomes a header of `grey`.
//  - kGaussian: separable binomial [1 4 6 4 1]/16 (sigma = 1), rounded, border replicated.
//  - kLoG: thesis Figure 5-1 kernel, floor(response / 8) + mid-grey (128 or 32768), saturated.
//  - kSobelX: x-Sobel clamped to [-cap, cap] then + cap (range 0..2 cap), like StereoBM;
//    for CV_16UC1 input cap is prefilter_cap * 256.
void applyPrefilter(const cv::Mat& grey, Prefilter prefilter, int prefilter_cap, cv::Mat* out);

}  // namespace embedded_stereo
