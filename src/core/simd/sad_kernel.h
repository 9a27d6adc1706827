// Interface between SadMatcher and its SIMD kernels. Each kernel translation unit
// (sad_kernel_<isa>.cpp) compiles sad_kernel_impl.h for one instruction set; SadMatcher picks
// one at run time. No intrinsics in this header.
#pragma once

#include <cstdint>

#include <opencv2/core.hpp>

#include "embedded_stereo/core/matcher_options.h"
#include "embedded_stereo/core/matching_evidence.h"

namespace embedded_stereo {
namespace simd {

// One stripe of centre rows [y_begin, y_end) of a matching pass.
struct KernelArgs {
  const cv::Mat* left = nullptr;          // CV_8UC1 (uint16 costs) or CV_16UC1 (uint32 costs)
  const cv::Mat* right_padded = nullptr;  // same type; column x_r lives at x_r + right_pad
  int right_pad = 0;                      // = max(0, max disparity)
  int width = 0, height = 0;              // of the images, pixels
  int radius = 0;                         // window_size / 2
  int min_disparity = 0, range = 0;       // searched disparities
  int padded_range = 0;                   // range rounded up to the vector width
  int right_offset = 0;                   // right-view buffer index = x_r + right_offset
  Subpixel subpixel = Subpixel::kOff;
  int y_begin = 0, y_end = 0;
  bool small_window = false;              // also the window 2 smaller (needs radius >= 2)
  MatchingEvidence* out = nullptr;        // rows y_begin..y_end-1 are written
};

// Per-stripe scratch memory, sized by bufferBytes().
struct StripeBuffers {
  void* column_sums = nullptr;   // (width + 1) * padded_range lanes: a zero column, then one per x
  void* window_sums = nullptr;   // padded_range lanes
  void* small_column_sums = nullptr;  // as column_sums, for the small window
  void* small_window_sums = nullptr;  // as window_sums, for the small window
  void* right_cost = nullptr;    // right_length lanes
  void* right_index = nullptr;   // right_length lanes
  int right_length = 0;
};

using StripeKernel = void (*)(const KernelArgs&, const StripeBuffers&);

// A kernel set for one instruction set.
struct KernelSet {
  const char* name;
  int lanes16;           // vector width in uint16 lanes (the 8-bit kernel pads to twice this)
  int lanes32;           // in uint32 lanes (the 16-bit kernel pads to twice this)
  StripeKernel match8;   // 8-bit pixels, uint16 costs (window_size^2 * 255 < 65535)
  StripeKernel match16;  // 16-bit pixels, uint32 costs
};

const KernelSet& baselineKernels();
#ifdef EMBEDDED_STEREO_HAVE_AVX2_KERNEL
const KernelSet& avx2Kernels();
#endif


}  // namespace simd
}  // namespace embedded_stereo
