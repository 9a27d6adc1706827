// Cost-volume kernels compiled for the avx2 instruction set (this file only, with the SAD kernel's,
// is built with -mavx2).
#include <immintrin.h>  // the AVX2 intrinsics OpenCV's intrin_avx.hpp uses
#include <algorithm>
#include <cstdint>
#include <cstdlib>
#include <vector>

#include <opencv2/core/hal/intrin.hpp>

#include "embedded_stereo/core/subpixel.h"
#include "cost_volume_kernel.h"
#include "sad_kernel.h"

namespace embedded_stereo {
namespace simd {
namespace avx2_cost_volume {
namespace {
#include "sad_kernel_impl.h"
#include "cost_volume_kernel_impl.h"
}  // namespace
}  // namespace avx2_cost_volume

const CostVolumeKernels& avx2CostVolumeKernels() {
  static const CostVolumeKernels set{avx2_cost_volume::kCostLanes, &avx2_cost_volume::censusTransform,
                                     &avx2_cost_volume::runPass, &avx2_cost_volume::combineWta};
  return set;
}

}  // namespace simd
}  // namespace embedded_stereo
