#include "fletcher32.h"

#include <algorithm>
#include <cstring>

#include "embedded_stereo/core/row_dispatch.h"

namespace embedded_stereo {
namespace fpga {
namespace {

constexpr size_t kLanes = 8;       // words a step
constexpr size_t kMostSteps = 256;  // steps a block: the lane sums below stay under 2^32

// Over a block w_0 .. w_{n-1} of n = kLanes * steps words, Fletcher's sums grow by
//   sum1 += S = sum_i w_i,   sum2 += n * sum1 + T,  T = sum_i (n - i) w_i.
// Word i = step g, lane l (i = g * kLanes + l): lane sums A_l = sum_g w_{g,l} and
// B_l = sum_g (steps - g) w_{g,l} (B += A after each step) give S = sum_l A_l and
// T = kLanes * sum_l B_l - sum_l l * A_l. B_l <= steps (steps + 1) / 2 * 65535 < 2^32.
#if defined(__GNUC__)
typedef uint16_t Words __attribute__((vector_size(kLanes * 2)));
typedef uint32_t Sums __attribute__((vector_size(kLanes * 4)));

// `copy` (if not null) gets the words as they are read.
EMBEDDED_STEREO_ROW_CLONES
void blockSums(const uint16_t* words, size_t steps, uint16_t* copy, uint64_t* s, uint64_t* t) {
  Sums a = {}, b = {};
  for (size_t g = 0; g < steps; ++g) {
    Words w;
    std::memcpy(&w, words + g * kLanes, sizeof(w));
    if (copy) std::memcpy(copy + g * kLanes, &w, sizeof(w));
    a += __builtin_convertvector(w, Sums);
    b += a;
  }
  uint64_t sa = 0, sb = 0, la = 0;
  for (size_t l = 0; l < kLanes; ++l) {
    sa += a[l];
    sb += b[l];
    la += l * a[l];
  }
  *s = sa;
  *t = kLanes * sb - la;
}
#else
void blockSums(const uint16_t* words, size_t steps, uint16_t* copy, uint64_t* s, uint64_t* t) {
  uint64_t sa = 0, st = 0;
  const size_t n = kLanes * steps;
  if (copy) std::memcpy(copy, words, n * sizeof(uint16_t));
  for (size_t i = 0; i < n; ++i) {
    sa += words[i];
    st += (n - i) * static_cast<uint64_t>(words[i]);
  }
  *s = sa;
  *t = st;
}
#endif

}  // namespace

void Fletcher32::add(const uint16_t* words, size_t count) { addRun(words, count, nullptr); }

void Fletcher32::addCopying(const uint16_t* words, size_t count, uint16_t* copy) {
  addRun(words, count, copy);
}

void Fletcher32::addRun(const uint16_t* words, size_t count, uint16_t* copy) {
  fold();  // sum1, sum2 < 65535: folding changes neither modulo 65535
  while (count >= kLanes) {
    const size_t steps = std::min(count / kLanes, kMostSteps), n = steps * kLanes;
    uint64_t s, t;
    blockSums(words, steps, copy, &s, &t);
    sum2_ = static_cast<uint32_t>((sum2_ + n * sum1_ + t) % 65535);
    sum1_ = static_cast<uint32_t>((sum1_ + s) % 65535);
    words += n;
    count -= n;
    if (copy) copy += n;
  }
  for (; count > 0; --count) {
    if (copy) *copy++ = *words;
    add(*words++);
  }
}

void Fletcher32::addSummed(uint32_t value, size_t count) {
  // A run's sums are s1 = sum of its words, s2 = sum of its running s1 (mod 65535); after
  // this one's sums each of its `count` steps also adds this sum1 to sum2.
  fold();
  const uint64_t s1 = (value & 0xFFFF) % 65535, s2 = (value >> 16) % 65535;
  sum2_ = static_cast<uint32_t>((sum2_ + (count % 65535) * static_cast<uint64_t>(sum1_) + s2) % 65535);
  sum1_ = static_cast<uint32_t>((sum1_ + s1) % 65535);
}

}  // namespace fpga
}  // namespace embedded_stereo
