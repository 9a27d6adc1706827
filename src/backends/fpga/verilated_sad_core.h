// hw/rtl/stereo_sad_core.v under Verilator: the Verilated core clocked a logic cycle at a time,
// its SRAM ports served by SramControllerModel on the device's SRAM words, its register port
// driven as the M6's 16-bit CPU bus drives it (an access every timing.cpu_bus_word_ns, the
// logic clock running meanwhile). The co-simulation tests drive it register by register; the
// emulator's `verilator` core (sad_core.h) runs bands through it. Two configurations of the same
// RTL (hw/registers.yaml's parts): the device's (VerilatedSadCore) and the modern part's with
// more lanes (ModernVerilatedSadCore, for its co-simulation and frame rates); and the device's
// for a part without multipliers (NoMultiplierVerilatedSadCore, MULTIPLIERS 0: the logic
// hw/pnr.sh places and routes on an iCE40), for its co-simulation.
#pragma once

#include <cstdint>
#include <memory>
#include <vector>

#include "sram_controller_model.h"

class Vstereo_sad_core;
class Vstereo_sad_core_modern;
class Vstereo_sad_core_no_multipliers;
class VerilatedContext;

namespace embedded_stereo {
namespace fpga {

template <class Top>
class BasicVerilatedSadCore {
 public:
  explicit BasicVerilatedSadCore(uint16_t* sram);
  ~BasicVerilatedSadCore();
  BasicVerilatedSadCore(const BasicVerilatedSadCore&) = delete;
  BasicVerilatedSadCore& operator=(const BasicVerilatedSadCore&) = delete;

  // Power-up reset: every register as after configuration of the FPGA.
  void powerUp();
  // One bus access each (the clock runs for its duration).
  void busWrite(uint32_t offset, uint16_t value);
  uint16_t busRead(uint32_t offset);
  // The interrupt line.
  bool interrupt() const;
  // The host reading SRAM words over the CPU bus meanwhile (the overlap: the last band's
  // results while the core runs the next): a word an access of cpu_bus_word_ns at most, each
  // access waiting for its answer from the SRAM controller (which serves the core first).
  struct HostReads {
    uint32_t first = 0, words = 0;  // SRAM words [first, first + words) in address order
    std::vector<uint16_t> got;      // what the host read
    uint64_t last_cycle = 0;        // the cycle of the run the last word came in (0: not all came)
  };
  // Clocks the core until STATUS.BUSY clears or `max_cycles` pass, with `reads` (if any) going
  // on meanwhile; the cycles clocked.
  uint64_t runWhileBusy(uint64_t max_cycles, HostReads* reads = nullptr);

 private:
  void tick();  // one logic clock cycle

  std::unique_ptr<VerilatedContext> context_;
  std::unique_ptr<Top> top_;
  SramControllerModel memory_;
  int bus_phase_ = 0;  // thousandths of a logic cycle left over from the last bus access
};

using VerilatedSadCore = BasicVerilatedSadCore<Vstereo_sad_core>;
using ModernVerilatedSadCore = BasicVerilatedSadCore<Vstereo_sad_core_modern>;
using NoMultiplierVerilatedSadCore = BasicVerilatedSadCore<Vstereo_sad_core_no_multipliers>;

}  // namespace fpga
}  // namespace embedded_stereo
