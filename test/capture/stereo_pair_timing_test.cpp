// StereoPairTiming on constructed timestamps: skew, pairs dropped beyond max_skew, and the
// re-alignment of two streams when one lags.
#include <gtest/gtest.h>

#include <cstdint>
#include <vector>

#include "embedded_stereo/capture/stereo_pair_timing.h"

namespace embedded_stereo {
namespace {

constexpr int64_t kMs = 1000000;
using Decision = StereoPairTiming::Decision;

TEST(StereoPairTiming, DeliversWithinMaxSkewAndMeasuresIt) {
  StereoPairTiming timing(10 * kMs);
  EXPECT_EQ(timing.judgeAndCount(1000 * kMs, 1003 * kMs), Decision::kDeliver);
  EXPECT_EQ(timing.judgeAndCount(1033 * kMs, 1026 * kMs), Decision::kDeliver);
  EXPECT_EQ(timing.judgeAndCount(1066 * kMs, 1076 * kMs), Decision::kDeliver);  // exactly max_skew
  const StereoSourceStatistics& s = timing.statistics();
  EXPECT_EQ(s.delivered, 3u);
  EXPECT_EQ(s.dropped_skew, 0u);
  EXPECT_DOUBLE_EQ(s.last_skew_ms, 10.0);
  EXPECT_DOUBLE_EQ(s.max_abs_skew_ms, 10.0);
}

TEST(StereoPairTiming, SignOfSkewIsRightMinusLeft) {
  StereoPairTiming timing(10 * kMs);
  timing.judgeAndCount(2000 * kMs, 1993 * kMs);
  EXPECT_DOUBLE_EQ(timing.statistics().last_skew_ms, -7.0);
  EXPECT_DOUBLE_EQ(timing.statistics().max_abs_skew_ms, 7.0);
}

TEST(StereoPairTiming, DropsBeyondMaxSkewAndRegrabsTheOlderSide) {
  StereoPairTiming timing(10 * kMs);
  EXPECT_EQ(timing.judgeAndCount(1000 * kMs, 1011 * kMs), Decision::kRegrabLeft);   // left older
  EXPECT_EQ(timing.judgeAndCount(1011 * kMs, 1000 * kMs), Decision::kRegrabRight);  // right older
  EXPECT_EQ(timing.statistics().dropped_skew, 2u);
  EXPECT_EQ(timing.statistics().delivered, 0u);
  EXPECT_DOUBLE_EQ(timing.statistics().max_abs_skew_ms, 0.0);  // dropped pairs do not count
}

// Two 30 Hz streams, the left one delivering frames three periods old at first (its queue held
// stale frames): the re-grab loop that a source runs drops three pairs, then stays aligned.
TEST(StereoPairTiming, RealignsALaggingStream) {
  const int64_t period = 33333333;
  std::vector<int64_t> left, right;
  for (int i = 0; i < 20; ++i) left.push_back(i * period + 2 * kMs);
  for (int i = 3; i < 20; ++i) right.push_back(i * period);
  StereoPairTiming timing(5 * kMs);
  size_t l = 0, r = 0;
  std::vector<std::pair<size_t, size_t>> pairs;
  while (l < left.size() && r < right.size()) {
    switch (timing.judgeAndCount(left[l], right[r])) {
      case Decision::kDeliver: pairs.emplace_back(l++, r++); break;
      case Decision::kRegrabLeft: ++l; break;
      case Decision::kRegrabRight: ++r; break;
    }
  }
  EXPECT_EQ(timing.statistics().dropped_skew, 3u);
  ASSERT_EQ(pairs.size(), 17u);
  for (const auto& p : pairs) EXPECT_EQ(p.first, p.second + 3);
  EXPECT_DOUBLE_EQ(timing.statistics().last_skew_ms, -2.0);
}

// Free-running cameras at slightly different rates: skew drifts; pairs beyond max_skew are
// dropped until the streams come together again, every delivered pair is within max_skew.
TEST(StereoPairTiming, DriftingStreamsNeverDeliverBeyondMaxSkew) {
  std::vector<int64_t> left, right;
  for (int i = 0; i < 300; ++i) left.push_back(int64_t(i) * 33333333);
  for (int i = 0; i < 300; ++i) right.push_back(int64_t(i) * 33000000 + 7 * kMs);
  StereoPairTiming timing(8 * kMs);
  size_t l = 0, r = 0;
  uint64_t delivered = 0;
  while (l < left.size() && r < right.size()) {
    const Decision d = timing.judgeAndCount(left[l], right[r]);
    if (d == Decision::kDeliver) {
      EXPECT_LE(std::llabs(right[r] - left[l]), 8 * kMs);
      ++l, ++r, ++delivered;
    } else if (d == Decision::kRegrabLeft) {
      EXPECT_LT(left[l], right[r]);
      ++l;
    } else {
      EXPECT_LT(right[r], left[l]);
      ++r;
    }
  }
  EXPECT_EQ(timing.statistics().delivered, delivered);
  EXPECT_GT(timing.statistics().dropped_skew, 0u);
  EXPECT_GT(delivered, 100u);
  EXPECT_LE(timing.statistics().max_abs_skew_ms, 8.0);
}

TEST(StereoPairTiming, DecodeErrorsAndResetAreCounted) {
  StereoPairTiming timing(1 * kMs);
  timing.countDecodeError();
  timing.judgeAndCount(0, 5 * kMs);
  EXPECT_EQ(timing.statistics().decode_errors, 1u);
  EXPECT_EQ(timing.statistics().dropped_skew, 1u);
  timing.reset();
  EXPECT_EQ(timing.statistics().decode_errors, 0u);
  EXPECT_EQ(timing.statistics().dropped_skew, 0u);
}

}  // namespace
}  // namespace embedded_stereo
