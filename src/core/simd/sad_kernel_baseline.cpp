// SAD stripe kernels compiled for the baseline instruction set: SSE2 on x86-64, NEON (Advanced
// SIMD, every aarch64 CPU has it) on aarch64, where the universal intrinsics are NEON's own
// instructions (vminvq_u16 for the horizontal minima, vzip for the argmin keys).

#include <algorithm>
#include <cstdint>

#include <opencv2/core/hal/intrin.hpp>

#include "embedded_stereo/core/subpixel.h"
#include "sad_kernel.h"

namespace embedded_stereo {
namespace simd {
namespace baseline {
namespace {
#include "sad_kernel_impl.h"
}  // namespace
}  // namespace baseline

const KernelSet& baselineKernels() {
#if CV_NEON
  static const char* const name = "neon";
#else
  static const char* const name = "baseline";
#endif
  static const KernelSet set{name, cv::v_uint16::nlanes, cv::v_uint32::nlanes,
                             &baseline::matchStripe<cv::v_uint16>, &baseline::matchStripe<cv::v_uint32>};
  return set;
}

}  // namespace simd
}  // namespace embedded_stereo
