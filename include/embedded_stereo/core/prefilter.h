// Prefilters of thesis chapters 3 and 5.2, integer arithmetic as an FPGA would use.
#pragma once

#include <opencv2/core.hpp>

#include "embedded_stereo/core/matcher_options.h"

namespace embedded_stereo {

// Applies the prefilter to a grey image (CV_8UC1 or CV_16UC1) and returns the filtered image.
// kNone returns `grey` itself (a header, no copy) and leaves `*buffer` alone; the others filter
// into `*buffer` (same size and type as `grey`; allocated once, then reused) and return a
// header of it. `*buffer` is never made a view of `grey`, so a buffer kept between frames
// never writes into an input that has been freed or still belongs to someone else.
//  - kGaussian: separable binomial [1 4 6 4 1]/16 (sigma = 1), rounded, border replicated.
//  - kLoG: thesis Figure 5-1 kernel, floor(response / 8) + mid-grey (128 or 32768), saturated.
//  - kSobelX: x-Sobel clamped to [-cap, cap] then + cap (range 0..2 cap), like StereoBM;
//    for CV_16UC1 input cap is prefilter_cap * 256.
cv::Mat applyPrefilter(const cv::Mat& grey, Prefilter prefilter, int prefilter_cap, cv::Mat* buffer);

}  // namespace embedded_stereo
