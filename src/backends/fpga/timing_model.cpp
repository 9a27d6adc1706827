#include "timing_model.h"

#include <algorithm>
#include <cmath>

namespace embedded_stereo {
namespace fpga {

namespace {

// The cycles a pass runs past its last column in the RTL (hw/rtl/stereo_sad_core.v's PASS_TAIL):
// the right-view tree's fill (its lanes skewed, log2(lanes) levels) or the selector chain's,
// whichever is longer, and a margin of 4.
int passTail(int lanes) {
  int levels = 0;
  while ((1 << levels) < lanes) ++levels;
  const int skew = lanes - 1;
  return std::max(2 * skew + levels + 4, skew + 4 + lanes) + 4;
}

}  // namespace

RunTiming runTiming(const BandRegisters& b, int lanes, bool uploaded) {
  const uint64_t width = b.width;
  const uint64_t sweeps = static_cast<uint64_t>(b.window) + 1 + b.output_rows;
  const uint64_t passes = (b.range + lanes - 1) / lanes;
  // pass_overhead_cycles holds for the device's lanes; more lanes fill a longer pipeline.
  const uint64_t pass_overhead =
      timing::kPassOverheadCycles + passTail(lanes) - passTail(limits::kParallelDisparities);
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
             static_cast<uint64_t>(b.output_rows) * (passes * (width + pass_overhead) + write_cycles);
  t.bus_words = (uploaded ? 2 * static_cast<uint64_t>(b.inputWords()) : 0) + b.resultWords() + kRegisterAccessesPerRun;
  return t;
}

uint64_t hiddenBusWords(const std::vector<uint64_t>& read_words, const std::vector<uint64_t>& cycles) {
  const double word_cycles = timing::kCpuBusWordSeconds * timing::kLogicClockHz;  // 1.85
  uint64_t hidden = 0;
  for (size_t k = 0; k + 1 < read_words.size() && k + 1 < cycles.size(); ++k) {
    hidden += std::min<uint64_t>(read_words[k], static_cast<uint64_t>(cycles[k + 1] / word_cycles));
  }
  return hidden;
}

int overlapBandRows(int width, int rows, int window) {
  if (rows < 1) return 1;
  const double readback_s = static_cast<double>(width) * rows * timing::kCpuBusWordSeconds;
  const double band_s = (timing::kStartCycles + (window + 1.0) * (width + timing::kSweepOverheadCycles)) /
                            timing::kLogicClockHz +
                        kRegisterAccessesPerRun * timing::kCpuBusWordSeconds;
  const int bands = std::max(1, static_cast<int>(std::lround(std::sqrt(readback_s / band_s))));
  return (rows + bands - 1) / bands;
}

}  // namespace fpga
}  // namespace embedded_stereo
