// Paces file playback at a rate: the instants at which the next pair is due.
#pragma once

#include <cstdint>

namespace embedded_stereo {

class PlaybackPacer {
 public:
  // `rate_hz` > 0 paces; 0 delivers at once.
  void start(double rate_hz);
  // Sleeps until the next pair is due and returns true, or, if it is due later than
  // `timeout_s` from now, sleeps `timeout_s` and returns false. After a stall longer than a
  // period the schedule restarts from now (no burst of late pairs).
  bool waitForNext(double timeout_s);

 private:
  int64_t period_ns_ = 0;
  int64_t next_due_ns_ = 0;  // CLOCK_MONOTONIC; 0 = not started
};

}  // namespace embedded_stereo
