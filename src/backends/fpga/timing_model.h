// The timing model of the FPGA device (docs/fpga_interface.md): logic cycles of a run, SRAM
// traffic at the batched read/write efficiency of thesis eq. 2.1, and the 16-bit CPU bus
// transfers of the host. The device model reports its CYCLES from it; the host adds the bus
// time to give the frame rate the M6 would reach.
#pragma once

#include <cstdint>

#include "device_memory.h"

namespace embedded_stereo {
namespace fpga {

struct RunTiming {
  uint64_t compute_cycles = 0;  // logic cycles of the SAD pipeline (start, context rows, output rows)
  uint64_t sram_words = 0;      // SRAM words read (both bands) and written (results)
  double sram_seconds = 0;      // at the SRAM clock, batched (eq. 2.1)
  double device_seconds = 0;    // the larger of compute and SRAM time (FIFOs overlap them)
  uint64_t cycles = 0;          // device_seconds in logic cycles (the CYCLES register)
  uint64_t bus_words = 0;       // 16-bit CPU bus accesses: bands up, results down, registers
  double bus_seconds = 0;
  double seconds() const { return device_seconds + bus_seconds; }
};

// Efficiency of the single-port SRAM when reads and writes are batched N at a time
// (thesis eq. 2.1): 2N / (2N + 1).
inline double sramEfficiency(int batch) { return 2.0 * batch / (2.0 * batch + 1.0); }

// Register accesses of one run over the CPU bus (geometry, addresses, control; status,
// frame id, checksum and cycles read back).
constexpr int kRegisterAccessesPerRun = 30;

RunTiming runTiming(const BandRegisters& band);

}  // namespace fpga
}  // namespace embedded_stereo
