#include "embedded_stereo/core/confidence/confidence_checks.h"

#include <algorithm>
#include <cstdlib>
#include <vector>

#include "embedded_stereo/core/row_dispatch.h"

#if defined(__GNUC__) && !defined(__clang__) && defined(__x86_64__)
#include <immintrin.h>
#define EMBEDDED_STEREO_HAVE_AVX2_GATHER 1
#else
#define EMBEDDED_STEREO_HAVE_AVX2_GATHER 0
#endif
#if defined(__aarch64__) && defined(__ARM_NEON)
#include <arm_neon.h>
#define EMBEDDED_STEREO_HAVE_NEON_GATHER 1
#else
#define EMBEDDED_STEREO_HAVE_NEON_GATHER 0
#endif

namespace embedded_stereo {

Status LeftRightCheck::checkEvidence(const MatchingEvidence& e) const {
  Status s = checkEvidencePlane(e.best_disparity, "best_disparity", e.size(), CV_16SC1, name());
  if (s.ok()) {
    s = checkEvidencePlane(e.right_disparity, "right_disparity", e.size(), CV_16SC1, name());
  }
  return s;
}

namespace {

// offset[x] = right[x - best[x]] - best[x], invalid where x - d leaves the row or the right
// disparity is invalid (scalar: a gather; an invalid best disparity, -32768, lands outside).
void gatherOffsetsScalar(const int16_t* __restrict best, const int16_t* __restrict right,
                         int begin, int cols, int16_t* __restrict offset) {
  for (int x = begin; x < cols; ++x) {
    const int d = best[x];
    const int xr = x - d;
    const int inside = static_cast<unsigned>(xr) < static_cast<unsigned>(cols);
    const int rd = right[inside ? xr : 0];
    offset[x] = static_cast<int16_t>((inside & (rd != kInvalidDisparity16)) ? rd - d
                                                                             : kInvalidDisparity16);
  }
}

#if EMBEDDED_STEREO_HAVE_AVX2_GATHER
// The same with AVX2 gathers, 8 pixels at a time. A 32-bit gather at byte 2 * xr - 2 reads
// right[xr - 1] and right[xr] (high half), so it never reads past the row; xr = 0 reads
// right[0], right[1] and takes the low half.
__attribute__((target("avx2"))) void gatherOffsetsAvx2(const int16_t* best, const int16_t* right,
                                                         int cols, int16_t* offset) {
  const __m256i lane = _mm256_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7);
  const __m256i columns = _mm256_set1_epi32(cols);
  const __m256i minus_one = _mm256_set1_epi32(-1), zero = _mm256_setzero_si256();
  const __m256i two = _mm256_set1_epi32(2);
  const __m256i invalid = _mm256_set1_epi32(kInvalidDisparity16);
  int x = 0;
  for (; x + 8 <= cols; x += 8) {
    const __m256i d =
        _mm256_cvtepi16_epi32(_mm_loadu_si128(reinterpret_cast<const __m128i*>(best + x)));
    const __m256i xr = _mm256_sub_epi32(_mm256_add_epi32(_mm256_set1_epi32(x), lane), d);
    const __m256i inside =
        _mm256_and_si256(_mm256_cmpgt_epi32(xr, minus_one), _mm256_cmpgt_epi32(columns, xr));
    const __m256i safe = _mm256_and_si256(xr, inside);  // 0 outside
    const __m256i bytes = _mm256_max_epi32(_mm256_sub_epi32(_mm256_slli_epi32(safe, 1), two), zero);
    const __m256i raw = _mm256_i32gather_epi32(reinterpret_cast<const int*>(right), bytes, 1);
    const __m256i high = _mm256_srai_epi32(raw, 16);
    const __m256i low = _mm256_srai_epi32(_mm256_slli_epi32(raw, 16), 16);
    const __m256i rd = _mm256_blendv_epi8(low, high, _mm256_cmpgt_epi32(safe, zero));
    const __m256i valid = _mm256_andnot_si256(_mm256_cmpeq_epi32(rd, invalid), inside);
    const __m256i off = _mm256_blendv_epi8(invalid, _mm256_sub_epi32(rd, d), valid);
    const __m128i packed =
        _mm_packs_epi32(_mm256_castsi256_si128(off), _mm256_extracti128_si256(off, 1));
    _mm_storeu_si128(reinterpret_cast<__m128i*>(offset + x), packed);
  }
  gatherOffsetsScalar(best, right, x, cols, offset);
}
#endif

#if EMBEDDED_STEREO_HAVE_NEON_GATHER
// The same with NEON (every aarch64 CPU has it), 8 pixels at a time. NEON has no gather: the 8
// right disparities are loaded lane by lane (at x_r, or at 0 outside the row), the bounds,
// validity, difference and narrowing are vector operations.
void gatherOffsetsNeon(const int16_t* best, const int16_t* right, int cols, int16_t* offset) {
  const int16_t lane_init[8] = {0, 1, 2, 3, 4, 5, 6, 7};
  const int32x4_t lane_lo = vmovl_s16(vld1_s16(lane_init)), lane_hi = vmovl_s16(vld1_s16(lane_init + 4));
  const int32x4_t columns = vdupq_n_s32(cols);
  const int16x8_t invalid = vdupq_n_s16(kInvalidDisparity16);
  int x = 0;
  for (; x + 8 <= cols; x += 8) {
    const int16x8_t d = vld1q_s16(best + x);
    const int32x4_t base = vdupq_n_s32(x);
    // x_r = x + lane - d in 32 bits (d = -32768 for an invalid best disparity).
    const int32x4_t xr_lo = vsubq_s32(vaddq_s32(base, lane_lo), vmovl_s16(vget_low_s16(d)));
    const int32x4_t xr_hi = vsubq_s32(vaddq_s32(base, lane_hi), vmovl_s16(vget_high_s16(d)));
    // Unsigned x_r < cols: inside the row.
    const uint32x4_t in_lo = vcltq_u32(vreinterpretq_u32_s32(xr_lo), vreinterpretq_u32_s32(columns));
    const uint32x4_t in_hi = vcltq_u32(vreinterpretq_u32_s32(xr_hi), vreinterpretq_u32_s32(columns));
    const uint16x8_t inside = vcombine_u16(vmovn_u32(in_lo), vmovn_u32(in_hi));
    int32_t index[8];
    vst1q_s32(index, vandq_s32(xr_lo, vreinterpretq_s32_u32(in_lo)));  // 0 outside
    vst1q_s32(index + 4, vandq_s32(xr_hi, vreinterpretq_s32_u32(in_hi)));
    int16x8_t rd = vdupq_n_s16(0);
    rd = vld1q_lane_s16(right + index[0], rd, 0);
    rd = vld1q_lane_s16(right + index[1], rd, 1);
    rd = vld1q_lane_s16(right + index[2], rd, 2);
    rd = vld1q_lane_s16(right + index[3], rd, 3);
    rd = vld1q_lane_s16(right + index[4], rd, 4);
    rd = vld1q_lane_s16(right + index[5], rd, 5);
    rd = vld1q_lane_s16(right + index[6], rd, 6);
    rd = vld1q_lane_s16(right + index[7], rd, 7);
    const uint16x8_t valid = vandq_u16(inside, vmvnq_u16(vceqq_s16(rd, invalid)));
    // rd - d as the scalar code computes it: in 32 bits, saturated to int16 (both valid:
    // |rd - d| fits, so the saturation only matters where the lane is replaced anyway).
    const int16x8_t diff = vcombine_s16(vqmovn_s32(vsubl_s16(vget_low_s16(rd), vget_low_s16(d))),
                                        vqmovn_s32(vsubl_s16(vget_high_s16(rd), vget_high_s16(d))));
    vst1q_s16(offset + x, vbslq_s16(valid, diff, invalid));
  }
  gatherOffsetsScalar(best, right, x, cols, offset);
}
#endif

void gatherOffsets(const int16_t* best, const int16_t* right, int cols, int16_t* offset) {
#if EMBEDDED_STEREO_HAVE_NEON_GATHER
  gatherOffsetsNeon(best, right, cols, offset);
  return;
#endif
#if EMBEDDED_STEREO_HAVE_AVX2_GATHER
  static const bool avx2 = __builtin_cpu_supports("avx2");
  if (avx2) {
    gatherOffsetsAvx2(best, right, cols, offset);
    return;
  }
#endif
  gatherOffsetsScalar(best, right, 0, cols, offset);
}

// Unmatched pixels' offsets, pass/fail and score (branch-free, vectorised).
EMBEDDED_STEREO_ROW_CLONES
int leftRightRow(const uint8_t* __restrict m, int16_t* __restrict offset, uint8_t* __restrict k,
                 float* __restrict sc, int cols, int max_diff) {
  const float inv = 1.0f / static_cast<float>(max_diff + 1);
  int failed = 0;
  for (int x = 0; x < cols; ++x) {
    offset[x] = m[x] ? offset[x] : static_cast<int16_t>(kInvalidDisparity16);
    const int magnitude = std::abs(static_cast<int>(offset[x]));  // 32768 if invalid
    const int fail = m[x] & (magnitude > max_diff);
    failed += fail;
    k[x] = static_cast<uint8_t>(k[x] & (fail ^ 1));
    sc[x] *= 1.0f - static_cast<float>(std::min(magnitude, max_diff + 1)) * inv;
  }
  return failed;
}

}  // namespace

int LeftRightCheck::evaluateRow(const MatchingEvidence& e, int y, const uint8_t* matched,
                                uint8_t* keep, float* score) const {
  const int cols = e.best_disparity.cols;
  // Offsets go to the plane, or to a per-thread row when nobody wants them.
  thread_local std::vector<int16_t> scratch;
  int16_t* offset;
  if (offset_ != nullptr) {
    offset = offset_->ptr<int16_t>(y);
  } else {
    if (scratch.size() < static_cast<size_t>(cols)) scratch.resize(cols);
    offset = scratch.data();
  }
  gatherOffsets(e.best_disparity.ptr<int16_t>(y), e.right_disparity.ptr<int16_t>(y), cols, offset);
  return leftRightRow(matched, offset, keep, score, cols, max_diff_);
}

}  // namespace embedded_stereo
