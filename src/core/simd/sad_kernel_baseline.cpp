// SAD stripe kernels compiled for the baseline instruction set.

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
  static const KernelSet set{"baseline", cv::v_uint16::nlanes, cv::v_uint32::nlanes,
                             &baseline::matchStripe<cv::v_uint16>, &baseline::matchStripe<cv::v_uint32>};
  return set;
}

}  // namespace simd
}  // namespace embedded_stereo
