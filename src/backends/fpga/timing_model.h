// The timing model of the FPGA device (docs/fpga_interface.md, docs/fpga_core.md): the logic
// cycles of the RTL core's phases for a band, its SRAM traffic, and the 16-bit CPU bus
// transfers of the host. The device model reports its CYCLES from it (the RTL measures its
// own, within 2 % of it); the host adds the bus time to give the frame rate the M6 would reach.
#pragma once

#include <cstdint>
#include <vector>

#include "device_memory.h"

namespace embedded_stereo {
namespace fpga {

struct RunTiming {
  uint64_t cycles = 0;     // logic cycles of the run (the CYCLES register)
  uint64_t bus_words = 0;  // 16-bit CPU bus accesses: bands up, results down, registers
};

// Efficiency of the single-port SRAM when reads and writes are batched N at a time
// (thesis eq. 2.1): 2N / (2N + 1). The core's phases read or write, never both, so it costs
// the core nothing; the camera interfaces' writes beside it would.
inline double sramEfficiency(int batch) { return 2.0 * batch / (2.0 * batch + 1.0); }

// Register accesses of one run over the CPU bus (geometry, addresses, control; status,
// frame id, checksum and cycles read back).
constexpr int kRegisterAccessesPerRun = 30;

// `lanes`: the part's SAD lanes (kParts: the device's, limits::kParallelDisparities, or the
// modern part's). `uploaded`: both input bands went up over the bus (false: a camera pair
// matched where it lies, only the results and the registers cross it).
RunTiming runTiming(const BandRegisters& band, int lanes = limits::kParallelDisparities, bool uploaded = true);

// The overlap (CAPABILITIES.OVERLAP): the host reads band k's results while band k + 1 runs.
// Of `read_words[k]` (band k's result words), as many as the bus carries in `cycles[k + 1]`
// (that band's run) are hidden behind it; the last band's are not. The bus words hidden.
uint64_t hiddenBusWords(const std::vector<uint64_t>& read_words, const std::vector<uint64_t>& cycles);

// Output rows a band for the overlap, `rows` result rows of `width` pixels matched in place
// with `window`: the band count B that minimises what the overlap leaves (the last band's
// read-back, readback / B) plus what more bands cost (B - 1 more bands' start, sweeps to fill
// the line buffers and registers): B = sqrt(readback / a band's cost).
int overlapBandRows(int width, int rows, int window);

}  // namespace fpga
}  // namespace embedded_stereo
