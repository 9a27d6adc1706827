// SAD stripe kernels compiled for the avx2 instruction set (this file only is built with -mavx2).
#include <immintrin.h>  // the AVX2 intrinsics OpenCV's intrin_avx.hpp uses
#include <algorithm>
#include <cstdint>

#include <opencv2/core/hal/intrin.hpp>

#include "embedded_stereo/core/subpixel.h"
#include "sad_kernel.h"

namespace embedded_stereo {
namespace simd {
namespace avx2 {
namespace {
#include "sad_kernel_impl.h"
}  // namespace
}  // namespace avx2

const KernelSet& avx2Kernels() {
  static const KernelSet set{"avx2", cv::v_uint16::nlanes, cv::v_uint32::nlanes,
                             &avx2::matchStripe<cv::v_uint16>, &avx2::matchStripe<cv::v_uint32>};
  return set;
}

}  // namespace simd
}  // namespace embedded_stereo
