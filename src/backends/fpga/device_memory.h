// The FPGA device's two memory regions as the host and the device both see them, and the
// register values of one run (a band). Everything else of the device interface comes from
// the generated embedded_stereo/hw/fpga_interface.h (hw/registers.yaml).
#pragma once

#include <array>
#include <atomic>
#include <cstddef>
#include <cstdint>
#include <utility>

#include "embedded_stereo/hw/fpga_interface.h"
#include "fletcher32.h"

namespace embedded_stereo {
namespace fpga {

// The register region (kRegisterWords 16-bit words) and the SRAM (kSramWords words; the 16
// data bits the CPU reaches of each 18-bit word: the two parity bits stay inside the FPGA).
// Registers are volatile: the other side (a board, another process) changes them behind the
// compiler's back. The SRAM is touched by one side at a time, the hand-over being START and
// the interrupt with deviceBarrier() on both sides, so bulk copies may use plain stores.
struct DeviceMemory {
  volatile uint16_t* registers = nullptr;
  uint16_t* sram = nullptr;

  uint16_t read(uint32_t offset) const { return registers[offset]; }
  void write(uint32_t offset, uint16_t value) { registers[offset] = value; }
  // A 32-bit value kept in a _LO / _HI register pair.
  uint32_t read32(uint32_t lo) const {
    return static_cast<uint32_t>(registers[lo]) | (static_cast<uint32_t>(registers[lo + 1]) << 16);
  }
  void write32(uint32_t lo, uint32_t value) {
    registers[lo] = static_cast<uint16_t>(value & 0xFFFF);
    registers[lo + 1] = static_cast<uint16_t>(value >> 16);
  }
};

// Orders register and memory accesses around a hand-over (START, the interrupt) between two
// processes or threads sharing the regions.
inline void deviceBarrier() { std::atomic_thread_fence(std::memory_order_seq_cst); }

// The registers of one run, as the core reads them at START.
struct BandRegisters {
  int width = 0;             // pixels per row
  int height = 0;            // input rows of the band
  int stride = 0;            // words between input rows
  int window = 0;            // odd window side
  int min_disparity = 0;     // signed
  int range = 0;             // disparities searched
  int prefilter = 0;         // 0 none, 1 x-Sobel
  int prefilter_cap = 0;     // 1..63
  int output_first_row = 0;  // band row of the first result row
  int output_rows = 0;       // result rows
  int result_words = result::kWordsPerPixel;  // per pixel: 6, or 4 without the neighbour costs
  int cost_low = 0, cost_high = 0xFFFF;       // minimum-SAD thresholds (flags in result word 1)
  int checks = 0;            // CHECKS: what the compact mode (result_words 1) does on the device
  int lr_max_diff = 0;       // pixels
  int uniqueness_ratio = 0;  // steps of 1/4096
  uint32_t left_base = 0, right_base = 0, result_base = 0;  // SRAM word addresses

  static BandRegisters read(const DeviceMemory& m) {
    BandRegisters b;
    b.width = m.read(reg::WIDTH);
    b.height = m.read(reg::HEIGHT);
    b.stride = m.read(reg::STRIDE);
    b.window = m.read(reg::WINDOW);
    b.min_disparity = static_cast<int16_t>(m.read(reg::MIN_DISPARITY));
    b.range = m.read(reg::RANGE);
    b.prefilter = m.read(reg::PREFILTER);
    b.prefilter_cap = m.read(reg::PREFILTER_CAP);
    b.output_first_row = m.read(reg::OUTPUT_FIRST_ROW);
    b.output_rows = m.read(reg::OUTPUT_ROWS);
    b.result_words = m.read(reg::RESULT_WORDS);
    b.cost_low = m.read(reg::COST_LOW);
    b.cost_high = m.read(reg::COST_HIGH);
    b.checks = m.read(reg::CHECKS);
    b.lr_max_diff = m.read(reg::LR_MAX_DIFF);
    b.uniqueness_ratio = m.read(reg::UNIQUENESS_RATIO);
    b.left_base = m.read32(reg::LEFT_BASE_LO);
    b.right_base = m.read32(reg::RIGHT_BASE_LO);
    b.result_base = m.read32(reg::RESULT_BASE_LO);
    return b;
  }
  // The registers of the band as (offset, value), in the order a host writes them: write()
  // stores them in the register region, the RTL core's bus (sad_core.cpp) replays them.
  using RegisterValue = std::pair<uint32_t, uint16_t>;
  std::array<RegisterValue, 22> registerValues() const {
    auto u16 = [](int v) { return static_cast<uint16_t>(v); };
    auto lo = [](uint32_t v) { return static_cast<uint16_t>(v & 0xFFFF); };
    auto hi = [](uint32_t v) { return static_cast<uint16_t>(v >> 16); };
    return {{{reg::WIDTH, u16(width)}, {reg::HEIGHT, u16(height)}, {reg::STRIDE, u16(stride)},
             {reg::WINDOW, u16(window)}, {reg::MIN_DISPARITY, static_cast<uint16_t>(static_cast<int16_t>(min_disparity))},
             {reg::RANGE, u16(range)}, {reg::PREFILTER, u16(prefilter)}, {reg::PREFILTER_CAP, u16(prefilter_cap)},
             {reg::OUTPUT_FIRST_ROW, u16(output_first_row)}, {reg::OUTPUT_ROWS, u16(output_rows)},
             {reg::RESULT_WORDS, u16(result_words)}, {reg::COST_LOW, u16(cost_low)}, {reg::COST_HIGH, u16(cost_high)},
             {reg::CHECKS, u16(checks)}, {reg::LR_MAX_DIFF, u16(lr_max_diff)},
             {reg::UNIQUENESS_RATIO, u16(uniqueness_ratio)},
             {reg::LEFT_BASE_LO, lo(left_base)}, {reg::LEFT_BASE_HI, hi(left_base)},
             {reg::RIGHT_BASE_LO, lo(right_base)}, {reg::RIGHT_BASE_HI, hi(right_base)},
             {reg::RESULT_BASE_LO, lo(result_base)}, {reg::RESULT_BASE_HI, hi(result_base)}}};
  }
  void write(DeviceMemory* m) const {
    for (const RegisterValue& r : registerValues()) m->write(r.first, r.second);
  }
  // The sweeps of the run read, in order, band row sweepRow(k) of both images for
  // k = 0 .. sweeps() - 1: the rows from the one above the first window's top to the one below
  // the last window's bottom, clamped to the band (the core's row reader, and what
  // INPUT_CHECKSUM_* cover: the host's expectation of them).
  int sweeps() const { return window + 1 + output_rows; }
  int sweepRow(int k) const {
    const int row = output_first_row - window / 2 - 1 + k;
    return row < 0 ? 0 : row > height - 1 ? height - 1 : row;
  }
  // Words of each input band and of the results.
  uint32_t inputWords() const { return static_cast<uint32_t>(stride) * height; }
  uint32_t resultWords() const {
    return static_cast<uint32_t>(output_rows) * width * result_words;
  }
};

// A pair of frames in the SRAM as the camera interfaces wrote them (registers CAMERA_*):
// view v's pixel words from base[v] (rows of (width + 1) / 2 words), its line checksums after
// them (camera::lineChecksumOffset()).
struct FramePair {
  int width = 0, height = 0;
  uint32_t base[2] = {0, 0};  // SRAM word addresses of the left and the right frame
  // The camera interfaces' Fletcher-32 of line y of view v, as the SRAM holds it now.
  uint32_t lineChecksum(const DeviceMemory& m, int view, int y) const {
    const uint16_t* sums = m.sram + base[view] + camera::lineChecksumOffset(width, height) +
                           static_cast<uint32_t>(camera::kLineChecksumWords) * y;
    return static_cast<uint32_t>(sums[0]) | (static_cast<uint32_t>(sums[1]) << 16);
  }
};

}  // namespace fpga
}  // namespace embedded_stereo
