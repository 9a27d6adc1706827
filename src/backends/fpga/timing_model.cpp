#include "timing_model.h"

#include <cmath>

namespace embedded_stereo {
namespace fpga {

RunTiming runTiming(const BandRegisters& b) {
  const uint64_t width = b.width;
  const uint64_t sweeps = static_cast<uint64_t>(b.window) + 1 + b.output_rows;
  const uint64_t passes = (b.range + limits::kParallelDisparities - 1) / limits::kParallelDisparities;
  // The writer offers two words a cycle; the SRAM takes sram_clock / logic_clock (1.6) a cycle.
  // The compact mode's writer takes a pixel a cycle (its checks look up the right view at
  // x - d, one read a cycle), below what the SRAM takes.
  const uint64_t write_cycles =
      b.result_words == result::kCompactWords
          ? width + timing::kCompactWriteOverheadCycles
          : static_cast<uint64_t>(std::ceil(width * b.result_words * timing::kLogicClockHz / timing::kSramClockHz)) +
                timing::kWriteOverheadCycles;
  RunTiming t;
  t.cycles = timing::kStartCycles + sweeps * (width + timing::kSweepOverheadCycles) +
             static_cast<uint64_t>(b.output_rows) * (passes * (width + timing::kPassOverheadCycles) + write_cycles);
  t.bus_words = 2 * static_cast<uint64_t>(b.inputWords()) + b.resultWords() + kRegisterAccessesPerRun;
  return t;
}

}  // namespace fpga
}  // namespace embedded_stereo
