#include "device_clock.h"

#include "embedded_stereo/hw/fpga_interface.h"

namespace embedded_stereo {
namespace fpga {

void DeviceClock::anchor(uint32_t latched, int64_t before_ns, int64_t after_ns) {
  anchored_ = true;
  last_ = anchor_cycles_ = latched;
  anchor_ns_ = before_ns + (after_ns - before_ns) / 2;
  uncertainty_ns_ = (after_ns - before_ns + 1) / 2;
}

int64_t DeviceClock::extend(uint32_t stamp) {
  const int32_t step = static_cast<int32_t>(stamp - static_cast<uint32_t>(last_));
  last_ += step;
  return last_;
}

int64_t DeviceClock::cyclesToNs(int64_t cycles) {
  // 1e9 / 50e6 = 20 exactly; the general form keeps a clock that does not divide 1 GHz right.
  constexpr int64_t hz = static_cast<int64_t>(timing::kLogicClockHz);
  return cycles / hz * 1000000000 + cycles % hz * 1000000000 / hz;
}

int64_t DeviceClock::wallNs(int64_t cycles) const { return anchor_ns_ + cyclesToNs(cycles - anchor_cycles_); }

}  // namespace fpga
}  // namespace embedded_stereo
