// Cost-volume kernels compiled for the baseline instruction set.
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
namespace baseline_cost_volume {
namespace {
#include "sad_kernel_impl.h"
#include "cost_volume_kernel_impl.h"
}  // namespace
}  // namespace baseline_cost_volume

const CostVolumeKernels& baselineCostVolumeKernels() {
  static const CostVolumeKernels set{baseline_cost_volume::kCostLanes, &baseline_cost_volume::censusTransform,
                                     &baseline_cost_volume::runPass, &baseline_cost_volume::combineWta};
  return set;
}

}  // namespace simd
}  // namespace embedded_stereo
