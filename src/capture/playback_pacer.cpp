#include "embedded_stereo/capture/playback_pacer.h"

#include <chrono>
#include <thread>

#include "embedded_stereo/capture/capture_clock.h"

namespace embedded_stereo {

void PlaybackPacer::start(double rate_hz) {
  period_ns_ = rate_hz > 0 ? int64_t(1e9 / rate_hz) : 0;
  next_due_ns_ = 0;
}

bool PlaybackPacer::waitForNext(double timeout_s) {
  const int64_t now = monotonicTimeNowNs();
  if (period_ns_ == 0) return true;
  if (next_due_ns_ == 0 || now - next_due_ns_ > period_ns_) next_due_ns_ = now;  // first or stalled
  const int64_t wait_ns = next_due_ns_ - now;
  const int64_t timeout_ns = int64_t(timeout_s * 1e9);
  if (wait_ns > timeout_ns) {
    std::this_thread::sleep_for(std::chrono::nanoseconds(timeout_ns > 0 ? timeout_ns : 0));
    return false;
  }
  if (wait_ns > 0) std::this_thread::sleep_for(std::chrono::nanoseconds(wait_ns));
  next_due_ns_ += period_ns_;
  return true;
}

}  // namespace embedded_stereo
