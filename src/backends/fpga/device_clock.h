// The device's cycle counter (32 bits of the 50 MHz logic clock, wrapping every 85.9 s) as
// host wall time. Method: at the first frame the host latches the counter (CAMERA_CONTROL
// LATCH_CLOCK) between two reads of CLOCK_REALTIME, four times, and takes the midpoint of the
// narrowest bracket as the wall time of its latched count (uncertain by half that bracket:
// the command's round trip; a busy or descheduled device side widens single ones). Every stamp
// after that is extended to 64 bits against the last one (a signed 32-bit difference: right
// while stamps come less than 42.9 s apart) and converted at the nominal clock rate from the
// anchor. The device's and the host's crystals drift apart (50 ppm: 0.18 s an hour): start()
// anchors again, nothing else corrects it.
#pragma once

#include <cstdint>

namespace embedded_stereo {
namespace fpga {

class DeviceClock {
 public:
  // The counter read `latched` while the host's wall clock was between `before_ns` and
  // `after_ns` (nanoseconds since the Unix epoch).
  void anchor(uint32_t latched, int64_t before_ns, int64_t after_ns);
  bool anchored() const { return anchored_; }
  // A 32-bit stamp of the counter as cycles since the anchor's count was 0 (64 bits), taken
  // as the nearest such value to the last stamp extended (or to the anchor).
  int64_t extend(uint32_t stamp);
  // Cycles (as extend() gives them) -> wall time, nanoseconds since the Unix epoch.
  int64_t wallNs(int64_t cycles) const;
  // Cycles -> nanoseconds (20 ns a cycle at 50 MHz).
  static int64_t cyclesToNs(int64_t cycles);
  // Half the bracket of the anchor, nanoseconds.
  int64_t uncertaintyNs() const { return uncertainty_ns_; }
  void reset() { anchored_ = false; }

 private:
  bool anchored_ = false;
  int64_t last_ = 0;          // the last extended value
  int64_t anchor_cycles_ = 0; // = the latched count, extended
  int64_t anchor_ns_ = 0;
  int64_t uncertainty_ns_ = 0;
};

}  // namespace fpga
}  // namespace embedded_stereo
