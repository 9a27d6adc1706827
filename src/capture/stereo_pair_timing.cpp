#include "embedded_stereo/capture/stereo_pair_timing.h"

#include <algorithm>
#include <cmath>

namespace embedded_stereo {

StereoPairTiming::Decision StereoPairTiming::judge(int64_t left_ns, int64_t right_ns) const {
  const int64_t skew_ns = right_ns - left_ns;
  if (skew_ns > max_skew_ns_) return Decision::kRegrabLeft;  // right is newer
  if (-skew_ns > max_skew_ns_) return Decision::kRegrabRight;
  return Decision::kDeliver;
}

StereoPairTiming::Decision StereoPairTiming::judgeAndCount(int64_t left_ns, int64_t right_ns) {
  const Decision decision = judge(left_ns, right_ns);
  if (decision == Decision::kDeliver) {
    countDelivered(left_ns, right_ns);
  } else {
    countDropped();
  }
  return decision;
}

void StereoPairTiming::countDelivered(int64_t left_ns, int64_t right_ns) {
  const double skew_ms = double(right_ns - left_ns) * 1e-6;
  ++statistics_.delivered;
  statistics_.last_skew_ms = skew_ms;
  statistics_.max_abs_skew_ms = std::max(statistics_.max_abs_skew_ms, std::fabs(skew_ms));
}

}  // namespace embedded_stereo
