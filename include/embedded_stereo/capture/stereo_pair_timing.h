// Pairing of a left and a right frame by capture time, without devices: the measured skew,
// dropping of pairs whose views are too far apart in time, and which side to grab again so
// that two free-running streams re-align. Used by the v4l2 source; tested on constructed
// timestamps.
#pragma once

#include <cstdint>

#include "embedded_stereo/capture/stereo_source.h"

namespace embedded_stereo {

class StereoPairTiming {
 public:
  // What to do with the two frames at hand.
  enum class Decision {
    kDeliver,     // |skew| <= max_skew: a pair
    kRegrabLeft,  // left is older by more than max_skew: discard it, grab the next left
    kRegrabRight  // right is older by more than max_skew: discard it, grab the next right
  };

  // `max_skew_ns`: largest |right - left| of a pair, nanoseconds, > 0.
  explicit StereoPairTiming(int64_t max_skew_ns = 10000000) : max_skew_ns_(max_skew_ns) {}

  // Judges frames captured at `left_ns` and `right_ns` (same clock). A pair beyond max_skew is
  // counted as dropped; the newer frame is kept and the older side grabbed again, so a stream
  // that lags by k frames is caught up in k re-grabs.
  Decision judge(int64_t left_ns, int64_t right_ns) const;
  // Judges and, if a pair, counts it delivered (judge() + countDelivered()).
  Decision judgeAndCount(int64_t left_ns, int64_t right_ns);
  // A judged pair that was delivered (decoded): updates delivered, last and largest |skew|.
  void countDelivered(int64_t left_ns, int64_t right_ns);
  // A pair dropped for its skew (what judge() found beyond max_skew).
  void countDropped() { ++statistics_.dropped_skew; }
  // A frame that could not be decoded (its pair is lost).
  void countDecodeError() { ++statistics_.decode_errors; }
  // Counters since construction or reset().
  const StereoSourceStatistics& statistics() const { return statistics_; }
  void reset() { statistics_ = StereoSourceStatistics(); }
  int64_t maxSkewNs() const { return max_skew_ns_; }

 private:
  int64_t max_skew_ns_;
  StereoSourceStatistics statistics_;
};

}  // namespace embedded_stereo
