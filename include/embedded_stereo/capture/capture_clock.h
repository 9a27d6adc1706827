// Clocks of the capture layer: wall time (the stamps of published pairs) and the mapping of
// a driver's CLOCK_MONOTONIC buffer timestamp to wall time.
#pragma once

#include <cstdint>

namespace embedded_stereo {

// CLOCK_REALTIME now, nanoseconds since the Unix epoch.
int64_t wallTimeNowNs();
// CLOCK_MONOTONIC now, nanoseconds.
int64_t monotonicTimeNowNs();
// The wall time of an instant given on CLOCK_MONOTONIC (nanoseconds): the instant shifted by
// the current offset between the two clocks (read back to back).
int64_t wallTimeOfMonotonicNs(int64_t monotonic_ns);

}  // namespace embedded_stereo
