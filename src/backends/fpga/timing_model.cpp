#include "timing_model.h"

#include <algorithm>
#include <cmath>

namespace embedded_stereo {
namespace fpga {

RunTiming runTiming(const BandRegisters& b) {
  RunTiming t;
  const uint64_t passes = (b.range + limits::kParallelDisparities - 1) / limits::kParallelDisparities;
  const uint64_t context_rows = b.height - b.output_rows;
  // Context rows stream into the line buffers a word (two pixels) a cycle per image; each
  // output row costs ceil(range / parallel) cycles a pixel plus the pipeline fill, its new
  // input rows arriving meanwhile.
  t.compute_cycles = timing::kStartCycles + context_rows * ((b.width + 1) / 2) +
                     static_cast<uint64_t>(b.output_rows) * (b.width * passes + timing::kRowLatencyCycles);
  t.sram_words = 2 * static_cast<uint64_t>(b.inputWords()) + b.resultWords();
  t.sram_seconds = t.sram_words / (timing::kSramClockHz * sramEfficiency(timing::kSramBatch));
  t.device_seconds = std::max(t.compute_cycles / timing::kLogicClockHz, t.sram_seconds);
  t.cycles = static_cast<uint64_t>(std::ceil(t.device_seconds * timing::kLogicClockHz));
  t.bus_words = 2 * static_cast<uint64_t>(b.inputWords()) + b.resultWords() + kRegisterAccessesPerRun;
  t.bus_seconds = t.bus_words * timing::kCpuBusWordSeconds;
  return t;
}

}  // namespace fpga
}  // namespace embedded_stereo
