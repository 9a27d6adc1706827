#include "embedded_stereo/capture/capture_clock.h"

#include <time.h>

namespace embedded_stereo {
namespace {
int64_t readClock(clockid_t clock) {
  timespec ts{};
  clock_gettime(clock, &ts);
  return int64_t(ts.tv_sec) * 1000000000LL + ts.tv_nsec;
}
}  // namespace

int64_t wallTimeNowNs() { return readClock(CLOCK_REALTIME); }
int64_t monotonicTimeNowNs() { return readClock(CLOCK_MONOTONIC); }

int64_t wallTimeOfMonotonicNs(int64_t monotonic_ns) {
  // Monotonic read twice around the wall clock: the offset at the midpoint.
  const int64_t m0 = readClock(CLOCK_MONOTONIC);
  const int64_t w = readClock(CLOCK_REALTIME);
  const int64_t m1 = readClock(CLOCK_MONOTONIC);
  const int64_t offset = w - (m0 + (m1 - m0) / 2);
  return monotonic_ns + offset;
}

}  // namespace embedded_stereo
