#include "timing_model.h"

#include <cmath>

namespace embedded_stereo {
namespace fpga {

RunTiming runTiming(const BandRegisters& b) {
  RunTiming t;
  const uint64_t width = b.width;
  t.sweeps = static_cast<uint64_t>(b.window) + 1 + b.output_rows;
  t.passes = (b.range + limits::kParallelDisparities - 1) / limits::kParallelDisparities;
  // The writer offers two words a cycle; the SRAM takes sram_clock / logic_clock (1.6) a cycle.
  const uint64_t row_words = width * b.result_words;
  t.write_cycles = static_cast<uint64_t>(std::ceil(row_words * timing::kLogicClockHz / timing::kSramClockHz)) +
                   timing::kWriteOverheadCycles;
  t.cycles = timing::kStartCycles + t.sweeps * (width + timing::kSweepOverheadCycles) +
             static_cast<uint64_t>(b.output_rows) * (t.passes * (width + timing::kPassOverheadCycles) + t.write_cycles);
  t.sram_words = t.sweeps * 2 * ((width + 1) / 2) + b.resultWords();
  t.device_seconds = t.cycles / timing::kLogicClockHz;
  t.bus_words = 2 * static_cast<uint64_t>(b.inputWords()) + b.resultWords() + kRegisterAccessesPerRun;
  t.bus_seconds = t.bus_words * timing::kCpuBusWordSeconds;
  return t;
}

}  // namespace fpga
}  // namespace embedded_stereo
