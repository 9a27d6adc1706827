// The RTL core (hw/rtl/stereo_sad_core.v) under Verilator, co-simulated through the same
// register interface as the device model: bit for bit against the device model on random
// bands, against the CPU backend through the FPGA backend's `verilator` device (random images,
// a band-split frame, Aloe at the thesis's 352x288/32/7x7 and at the defaults) and through an
// fpga_emulator process running it (--core verilator); its refusals, reset, interrupt and
// limits as the interface says; its measured cycles within 2 % of the timing model.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>

#include <opencv2/imgproc.hpp>

#include <random>
#include <string>
#include <vector>

#include "../support/test_data.h"
#include "embedded_stereo/backends/cpu_backend.h"
#include "embedded_stereo/backends/fpga_backend.h"
#include "embedded_stereo/core/grey_image.h"
#include "fpga_emulator_process.h"
#include "fpga_evidence_checks.h"
#include "../../src/backends/fpga/device_emulator.h"
#include "../../src/backends/fpga/fpga_driver.h"
#include "../../src/backends/fpga/pixel_words.h"
#include "../../src/backends/fpga/sad_core_model.h"
#include "../../src/backends/fpga/timing_model.h"
#include "../../src/backends/fpga/verilated_sad_core.h"

namespace embedded_stereo {
namespace {

using namespace fpga;

// The RTL core on its own SRAM, driven over its bus, and the device model on a copy; `Core`
// is the Verilated configuration of part `kPart` of hw/registers.yaml (its lanes).
template <class Core, int kPart>
class RtlCoreOf : public ::testing::Test {
 protected:
  static constexpr int kLanes = kParts[kPart].lanes;
  RtlCoreOf() : rtl_sram_(kSramWords, 0), model_sram_(kSramWords, 0), core_(rtl_sram_.data()) { core_.powerUp(); }

  void writeBand(const BandRegisters& b, uint16_t frame_id) {
    core_.busWrite(reg::FRAME_ID, frame_id);
    for (const BandRegisters::RegisterValue& r : b.registerValues()) core_.busWrite(r.first, r.second);
  }
  uint32_t read32(uint32_t lo) { return core_.busRead(lo) | (static_cast<uint32_t>(core_.busRead(lo + 1)) << 16); }

  // Random input bands on both SRAMs and a known pattern where the results go.
  void fill(const BandRegisters& b, std::mt19937* rng) {
    for (uint32_t i = 0; i < b.inputWords(); ++i) {
      // mostly small differences (near ties), sometimes anything
      const uint16_t l = (*rng)() % 4 ? static_cast<uint16_t>((*rng)() & 0x3F3F) : static_cast<uint16_t>((*rng)());
      const uint16_t r = (*rng)() % 4 ? static_cast<uint16_t>((*rng)() & 0x3F3F) : static_cast<uint16_t>((*rng)());
      rtl_sram_[b.left_base + i] = model_sram_[b.left_base + i] = l;
      rtl_sram_[b.right_base + i] = model_sram_[b.right_base + i] = r;
    }
    markResults(b);
  }

  // The result region and 16 words past it in both memories, marked (to see what is written).
  void markResults(const BandRegisters& b) {
    for (uint32_t i = 0; i < b.resultWords() + 16; ++i) rtl_sram_[b.result_base + i] = model_sram_[b.result_base + i] = 0x5A5A;
  }

  // A textured left image and the right image it makes at disparity `d` (R(x) = L(x + d)) with
  // noise of a row's own amplitude (1 to 64 grey levels): best costs from near 0 to large,
  // second-best costs from near the best's to many times it (the uniqueness test's whole range).
  void fillShifted(const BandRegisters& b, int d, std::mt19937* rng) {
    const int W = b.width;
    std::vector<uint8_t> left(W), right(W);
    for (int y = 0; y < b.height; ++y) {
      for (int x = 0; x < W; ++x) left[x] = static_cast<uint8_t>((*rng)() % 256);
      const int noise = 1 << (2 * ((*rng)() % 4));
      for (int x = 0; x < W; ++x) {
        const int r = left[std::min(x + d, W - 1)] + static_cast<int>((*rng)() % noise) - noise / 2;
        right[x] = static_cast<uint8_t>(std::clamp(r, 0, 255));
      }
      const uint32_t row = static_cast<uint32_t>(y) * b.stride;
      for (auto* sram : {&rtl_sram_, &model_sram_}) {
        packRow(left.data(), W, sram->data() + b.left_base + row);
        packRow(right.data(), W, sram->data() + b.right_base + row);
      }
    }
    markResults(b);
  }

  // Runs `b` on both and compares results (and the words after them), checksum and cycles.
  void expectSameRun(const BandRegisters& b, uint16_t frame_id, const std::string& what) {
    ASSERT_EQ(checkBand(b), error::NONE) << what;
    SadCoreScratch scratch;
    const CoreChecksums model_sums = runSadCore(b, model_sram_.data(), &scratch);
    writeBand(b, frame_id);
    core_.busWrite(reg::CONTROL, bits::CONTROL_START | bits::CONTROL_IRQ_ENABLE);
    const uint64_t ran = core_.runWhileBusy(uint64_t(1) << 30);
    const uint16_t status = core_.busRead(reg::STATUS);
    ASSERT_EQ(status, bits::STATUS_DONE | bits::STATUS_IRQ_PENDING) << what;
    EXPECT_TRUE(core_.interrupt()) << what;
    core_.busWrite(reg::CONTROL, bits::CONTROL_IRQ_ACK);
    EXPECT_FALSE(core_.interrupt()) << what;
    EXPECT_EQ(core_.busRead(reg::RESULT_FRAME_ID), frame_id) << what;
    int differ = 0;
    for (uint32_t i = 0; i < b.resultWords() + 16; ++i) {
      if (rtl_sram_[b.result_base + i] != model_sram_[b.result_base + i] && differ++ == 0) {
        const uint32_t row = i / (b.width * b.result_words), plane = i / b.width % b.result_words, x = i % b.width;
        ADD_FAILURE() << what << ": result row " << row << " word " << plane << " x " << x << ": RTL "
                      << rtl_sram_[b.result_base + i] << ", model " << model_sram_[b.result_base + i];
      }
    }
    EXPECT_EQ(differ, 0) << what << ": words that differ";
    EXPECT_EQ(read32(reg::RESULT_CHECKSUM_LO), model_sums.result) << what;
    EXPECT_EQ(read32(reg::INPUT_CHECKSUM_LEFT_LO), model_sums.input_left) << what;
    EXPECT_EQ(read32(reg::INPUT_CHECKSUM_RIGHT_LO), model_sums.input_right) << what;
    const uint32_t cycles = read32(reg::CYCLES_LO);
    EXPECT_NEAR(static_cast<double>(cycles), static_cast<double>(ran), 2) << what << ": CYCLES is what the core ran";
    const double modelled = static_cast<double>(runTiming(b, kLanes).cycles);
    EXPECT_NEAR(cycles / modelled, 1.0, 0.02) << what << ": RTL " << cycles << " cycles, timing model " << modelled;
    worst_ = std::max(worst_, std::abs(cycles / modelled - 1.0));
  }

  // `count` random bands back to back (no reset between them) through expectSameRun().
  void expectRandomBands(unsigned seed, int count) {
    std::mt19937 rng(seed);
    for (int i = 0; i < count; ++i) {
      const BandRegisters b = randomBand(&rng);
      fill(b, &rng);
      expectSameRun(b, static_cast<uint16_t>(i), describe(b));
      if (HasFailure()) return;
    }
  }

  // The overlap (CAPABILITIES.OVERLAP): a compact CIF band of 32 result rows run alone, then
  // again while the host reads the last band's results (a CIF band's worth, elsewhere in the
  // SRAM) over the CPU bus through the SRAM controller. Every host word is read before the band
  // ends, right; the core's words are the model's either way; its cycles grow by at most 2 %
  // and stay within 2 % of the timing model (the core leaves the SRAM idle in its passes).
  void expectOverlap() {
    BandRegisters b;
    b.width = 352;
    b.window = 7;
    b.height = 32 + 8;
    b.stride = 176;
    b.range = 32;
    b.prefilter = 1;
    b.prefilter_cap = 31;
    b.output_first_row = 4;
    b.output_rows = 32;
    b.result_words = result::kCompactWords;
    b.checks = bits::CHECKS_LEFT_RIGHT | bits::CHECKS_UNIQUENESS | 1 << bits::CHECKS_SUBPIXEL_SHIFT;
    b.lr_max_diff = 1;
    b.uniqueness_ratio = 819;
    b.left_base = 0;
    b.right_base = 8000;
    b.result_base = 20000;
    std::mt19937 rng(21);
    fill(b, &rng);
    const uint32_t last_results = 40000, words = 352 * 32;
    for (uint32_t i = 0; i < words; ++i) rtl_sram_[last_results + i] = model_sram_[last_results + i] = rng();
    expectSameRun(b, 1, "alone");
    const uint32_t alone = read32(reg::CYCLES_LO);
    for (uint32_t i = 0; i < b.resultWords(); ++i) rtl_sram_[b.result_base + i] = 0x5A5A;
    writeBand(b, 2);
    core_.busWrite(reg::CONTROL, bits::CONTROL_START | bits::CONTROL_IRQ_ENABLE | bits::CONTROL_IRQ_ACK);
    typename Core::HostReads reads;
    reads.first = last_results;
    reads.words = words;
    const uint64_t ran = core_.runWhileBusy(uint64_t(1) << 30, &reads);
    ASSERT_EQ(reads.got.size(), words) << "the host read every word before the band ended";
    EXPECT_GT(reads.last_cycle, 0u);
    EXPECT_TRUE(std::equal(reads.got.begin(), reads.got.end(), model_sram_.begin() + last_results));
    EXPECT_TRUE(std::equal(rtl_sram_.begin() + b.result_base, rtl_sram_.begin() + b.result_base + b.resultWords(),
                           model_sram_.begin() + b.result_base))
        << "the core's results unchanged by the host's reads";
    const uint32_t overlapped = read32(reg::CYCLES_LO);
    EXPECT_NEAR(static_cast<double>(overlapped), static_cast<double>(ran), 2);
    EXPECT_LE(overlapped, alone * 1.02) << "alone " << alone << ", with the host reading " << overlapped;
    EXPECT_NEAR(overlapped / static_cast<double>(runTiming(b, kLanes).cycles), 1.0, 0.02);
    std::printf("overlap, %d lanes: band %u cycles alone, %u with the host reading %u words (its last word at "
                "cycle %llu)\n",
                kLanes, alone, overlapped, words, static_cast<unsigned long long>(reads.last_cycle));
  }

  static BandRegisters randomBand(std::mt19937* rng) {
    BandRegisters b;
    b.window = 3 + 2 * static_cast<int>((*rng)() % 5);
    b.width = std::max<int>(b.window, 8 + (*rng)() % 90);
    b.height = b.window + 1 + (*rng)() % 10;
    b.stride = (b.width + 1) / 2 + (*rng)() % 3;
    b.min_disparity = static_cast<int>((*rng)() % 48) - 24;
    b.range = 1 + (*rng)() % 40;
    b.prefilter = (*rng)() % 2;
    b.prefilter_cap = 1 + (*rng)() % 63;
    const int r = b.window / 2;
    b.output_first_row = r + (*rng)() % (b.height - 2 * r);
    b.output_rows = 1 + (*rng)() % (b.height - r - b.output_first_row);
    const int words[] = {result::kWordsPerPixel, result::kWordsWithoutNeighbourCosts, result::kCompactWords};
    b.result_words = words[(*rng)() % 3];
    // the compact mode's checks, any combination (ignored by the other modes)
    b.checks = static_cast<int>((*rng)() % 8) | static_cast<int>((*rng)() % 3) << bits::CHECKS_SUBPIXEL_SHIFT;
    b.lr_max_diff = static_cast<int>((*rng)() % 4);
    b.uniqueness_ratio = static_cast<int>((*rng)() % 3 ? (*rng)() % 2000 : (*rng)() % 40961);
    // thresholds around the costs of these bands (about 32 a window pixel), or none
    b.cost_low = (*rng)() % 3 ? static_cast<int>((*rng)() % (16 * b.window * b.window)) : 0;
    b.cost_high = (*rng)() % 3 ? b.cost_low + static_cast<int>((*rng)() % (40 * b.window * b.window)) : 0xFFFF;
    b.left_base = 100 + (*rng)() % 1000;
    b.right_base = 40000 + (*rng)() % 1000;
    b.result_base = 90000 + (*rng)() % 1000;
    return b;
  }
  static std::string describe(const BandRegisters& b) {
    return std::to_string(b.width) + "x" + std::to_string(b.height) + " stride " + std::to_string(b.stride) +
           " window " + std::to_string(b.window) + " disparities " + std::to_string(b.min_disparity) + "+" +
           std::to_string(b.range) + " prefilter " + std::to_string(b.prefilter) + " cap " +
           std::to_string(b.prefilter_cap) + " rows " + std::to_string(b.output_first_row) + "+" +
           std::to_string(b.output_rows) + " words " + std::to_string(b.result_words) + " thresholds " +
           std::to_string(b.cost_low) + ".." + std::to_string(b.cost_high) + " checks " + std::to_string(b.checks) +
           " lr " + std::to_string(b.lr_max_diff) + " ratio " + std::to_string(b.uniqueness_ratio);
  }

  std::vector<uint16_t> rtl_sram_, model_sram_;
  Core core_;
  double worst_ = 0;
};
using RtlCore = RtlCoreOf<VerilatedSadCore, 0>;
using ModernRtlCore = RtlCoreOf<ModernVerilatedSadCore, 1>;
using NoMultiplierRtlCore = RtlCoreOf<NoMultiplierVerilatedSadCore, 0>;

// A full row with every disparity at the largest window, compact, with the checks on.
BandRegisters fullRowBand() {
  BandRegisters wide;
  wide.width = 640;
  wide.height = 12;
  wide.stride = 320;
  wide.window = 11;
  wide.range = 128;
  wide.prefilter = 1;
  wide.prefilter_cap = 31;
  wide.output_first_row = 5;
  wide.output_rows = 2;
  wide.result_words = result::kCompactWords;
  wide.checks = bits::CHECKS_LEFT_RIGHT | bits::CHECKS_UNIQUENESS | (1 << bits::CHECKS_SUBPIXEL_SHIFT);
  wide.lr_max_diff = 1;
  wide.uniqueness_ratio = 819;
  wide.left_base = 0;
  wide.right_base = 10000;
  wide.result_base = 20000;
  return wide;
}

TEST_F(RtlCore, IdentityCapabilitiesAndLimitsAreTheInterfaces) {
  EXPECT_EQ(core_.busRead(reg::IDENTITY_MAGIC), kMagic);
  EXPECT_EQ(core_.busRead(reg::IDENTITY_VERSION), kVersion);
  EXPECT_EQ(core_.busRead(reg::LIMIT_MAX_WIDTH), limits::kMaxWidth);
  EXPECT_EQ(core_.busRead(reg::LIMIT_MAX_RANGE), limits::kMaxRange);
  EXPECT_EQ(core_.busRead(reg::LIMIT_PARALLEL), limits::kParallelDisparities);
  // What the device model's power-up shows, without the camera interfaces and the SRAM
  // controller's overlap (the board's, not the core's).
  std::vector<uint16_t> registers(kRegisterWords), sram(kSramWords);
  DeviceEmulator model({registers.data(), sram.data()}, FaultInjection());
  model.powerUp();
  const uint16_t cameras =
      bits::CAPABILITIES_CAMERA_LEFT | bits::CAPABILITIES_CAMERA_RIGHT | bits::CAPABILITIES_OVERLAP;
  EXPECT_EQ(core_.busRead(reg::CAPABILITIES), registers[reg::CAPABILITIES] & ~cameras);
  EXPECT_EQ(core_.busRead(reg::LIMIT_WINDOWS), registers[reg::LIMIT_WINDOWS]);
  EXPECT_EQ(core_.busRead(reg::STATUS), 0);
  core_.busWrite(reg::SCRATCH, 0xBEEF);
  EXPECT_EQ(core_.busRead(reg::SCRATCH), 0xBEEF);
  EXPECT_EQ(core_.busRead(reg::CAMERA_STATUS), 0) << "the camera block answers its own registers";
}

// Random bands back to back (no reset between them): every result word, the checksum and the
// frame id as the device model's; the measured cycles within 2 % of the timing model.
TEST_F(RtlCore, RandomBandsEqualTheDeviceModel) {
  expectRandomBands(20261216, 120);
  if (HasFailure()) return;
  std::printf("timing model against the RTL over 120 bands: worst %.2f %%\n", 100 * worst_);
}

// The modern part's configuration (16 lanes: the same RTL, LANES by parameter): the same words as
// the device model, its cycles within 2 % of the timing model with its lanes.
TEST_F(ModernRtlCore, RandomBandsEqualTheDeviceModel) {
  EXPECT_EQ(core_.busRead(reg::LIMIT_PARALLEL), kLanes);
  expectRandomBands(20261223, 60);
  if (HasFailure()) return;
  std::mt19937 rng(60);
  BandRegisters wide = fullRowBand();
  fill(wide, &rng);
  expectSameRun(wide, 61, describe(wide));
  std::printf("timing model against the %d-lane RTL over 61 bands: worst %.2f %%\n", kLanes, 100 * worst_);
}

// The core's limits: 640-pixel rows, window 11 and 3, 128 disparities from -128 and up to 255,
// a band exactly a window high, a row exactly a window wide.
// The device's configuration without multipliers (MULTIPLIERS 0, an iCE40's: the band checks'
// products by shift and add, the uniqueness product over three stages): the same words and
// cycles as the device model, the largest uniqueness ratio included.
TEST_F(NoMultiplierRtlCore, RandomBandsEqualTheDeviceModel) {
  expectRandomBands(20261224, 60);
  if (HasFailure()) return;
  std::mt19937 rng(61);
  BandRegisters wide = fullRowBand();
  wide.prefilter = 0;  // grey levels as they are: the largest costs, the product's widest operands
  for (const int ratio : {10 * result::kUniquenessOne, 3 * result::kUniquenessOne, 819}) {
    wide.uniqueness_ratio = static_cast<uint16_t>(ratio);
    fillShifted(wide, 37, &rng);
    expectSameRun(wide, static_cast<uint16_t>(ratio), describe(wide));
  }
}

TEST_F(RtlCore, TheHostReadsTheLastBandsResultsWhileTheNextRuns) { expectOverlap(); }
TEST_F(ModernRtlCore, TheHostReadsTheLastBandsResultsWhileTheNextRuns) { expectOverlap(); }

TEST_F(RtlCore, LimitsOfTheCore) {
  std::mt19937 rng(7);
  struct Case { int width, height, window, min_disparity, range, prefilter; };
  const Case cases[] = {{640, 12, 11, 0, 128, 1}, {640, 11, 11, -128, 128, 0}, {300, 5, 5, 128, 128, 1},
                        {3, 3, 3, 0, 1, 1}, {11, 11, 11, -5, 16, 1}, {17, 4, 3, 250, 6, 0}};
  for (const Case& c : cases) {
    BandRegisters b;
    b.width = c.width;
    b.height = c.height;
    b.stride = (c.width + 1) / 2;
    b.window = c.window;
    b.min_disparity = c.min_disparity;
    b.range = c.range;
    b.prefilter = c.prefilter;
    b.prefilter_cap = 63;
    b.output_first_row = c.window / 2;
    b.output_rows = c.height - 2 * (c.window / 2);
    b.left_base = 0;
    b.right_base = 10000;
    b.result_base = 20000;
    fill(b, &rng);
    expectSameRun(b, 3, describe(b));
  }
}

// Every refusal of the device model, with its code, counted, with the interrupt; no result
// word written.
TEST_F(RtlCore, RefusesWhatTheDeviceModelRefuses) {
  BandRegisters good;
  good.width = 40;
  good.height = 9;
  good.stride = 20;
  good.window = 5;
  good.range = 16;
  good.prefilter = 1;
  good.prefilter_cap = 31;
  good.output_first_row = 2;
  good.output_rows = 5;
  good.left_base = 0;
  good.right_base = 1000;
  good.result_base = 2000;
  std::vector<std::pair<std::string, BandRegisters>> bad;
  auto add = [&](const std::string& what, auto change) {
    BandRegisters b = good;
    change(&b);
    bad.emplace_back(what, b);
  };
  add("even window", [](BandRegisters* b) { b->window = 4; });
  add("window 13", [](BandRegisters* b) { b->window = 13; b->height = 20; b->output_first_row = 6; });
  add("window 1", [](BandRegisters* b) { b->window = 1; });
  add("too wide", [](BandRegisters* b) { b->width = 641; b->stride = 321; });
  add("narrower than the window", [](BandRegisters* b) { b->width = 4; b->stride = 2; });
  add("stride short", [](BandRegisters* b) { b->stride = 19; });
  add("no rows", [](BandRegisters* b) { b->output_rows = 0; });
  add("first row inside the border", [](BandRegisters* b) { b->output_first_row = 1; });
  add("rows past the band", [](BandRegisters* b) { b->output_rows = 6; });
  add("no disparities", [](BandRegisters* b) { b->range = 0; });
  add("129 disparities", [](BandRegisters* b) { b->range = 129; });
  add("min -129", [](BandRegisters* b) { b->min_disparity = -129; });
  add("max 256", [](BandRegisters* b) { b->min_disparity = 241; });
  add("prefilter 2", [](BandRegisters* b) { b->prefilter = 2; });
  add("cap 0", [](BandRegisters* b) { b->prefilter_cap = 0; });
  add("cap 64", [](BandRegisters* b) { b->prefilter_cap = 64; });
  add("result words 5", [](BandRegisters* b) { b->result_words = 5; });
  add("results on the left band", [](BandRegisters* b) { b->result_base = 100; });
  add("results on the right band", [](BandRegisters* b) { b->result_base = 1100; });
  add("left band past the SRAM", [](BandRegisters* b) { b->left_base = kSramWords - 100; });
  add("results past the SRAM", [](BandRegisters* b) { b->result_base = kSramWords - 10; });
  add("base high bits", [](BandRegisters* b) { b->right_base = 0x80000u + 1000; });
  int failed = 0;
  for (const auto& c : bad) {
    const uint16_t expected = checkBand(c.second);
    ASSERT_NE(expected, error::NONE) << c.first;
    for (uint32_t i = 0; i < 1000; ++i) rtl_sram_[good.result_base + i] = 0x5A5A;
    writeBand(c.second, 9);
    core_.busWrite(reg::CONTROL, bits::CONTROL_START | bits::CONTROL_IRQ_ENABLE);
    core_.runWhileBusy(1000);
    const uint16_t status = core_.busRead(reg::STATUS);
    EXPECT_EQ(status & (bits::STATUS_ERROR | bits::STATUS_DONE | bits::STATUS_BUSY), bits::STATUS_ERROR) << c.first;
    EXPECT_EQ(status >> bits::STATUS_ERROR_CODE_SHIFT, expected) << c.first;
    EXPECT_TRUE(core_.interrupt()) << c.first;
    EXPECT_EQ(core_.busRead(reg::RUNS_FAILED), ++failed) << c.first;
    for (uint32_t i = 0; i < 1000; ++i) ASSERT_EQ(rtl_sram_[good.result_base + i], 0x5A5A) << c.first;
    core_.busWrite(reg::CONTROL, bits::CONTROL_IRQ_ACK);
  }
  EXPECT_EQ(core_.busRead(reg::RUNS_DONE), 0);
}

// RESET in the middle of a run (reads in flight, results half written) stops it at once; the
// next run is exact, and a START while busy is ignored.
TEST_F(RtlCore, ResetAbortsARunAndTheNextIsExact) {
  std::mt19937 rng(3);
  BandRegisters b;
  b.width = 200;
  b.height = 30;
  b.stride = 100;
  b.window = 9;
  b.range = 48;
  b.min_disparity = -4;
  b.prefilter = 1;
  b.prefilter_cap = 15;
  b.output_first_row = 4;
  b.output_rows = 22;
  b.left_base = 0;
  b.right_base = 5000;
  b.result_base = 10000;
  fill(b, &rng);
  for (const uint64_t after : {uint64_t(300), uint64_t(9000), uint64_t(20000)}) {
    writeBand(b, 1);
    core_.busWrite(reg::CONTROL, bits::CONTROL_START);
    EXPECT_EQ(core_.runWhileBusy(after), after) << "still busy after " << after;
    core_.busWrite(reg::CONTROL, bits::CONTROL_START);  // ignored: busy
    core_.busWrite(reg::CONTROL, bits::CONTROL_RESET);
    EXPECT_EQ(core_.busRead(reg::STATUS), 0) << after;
    core_.runWhileBusy(100);
    EXPECT_EQ(core_.busRead(reg::STATUS), 0) << after;
  }
  EXPECT_EQ(core_.busRead(reg::RESETS), 3);
  EXPECT_EQ(core_.busRead(reg::RUNS_DONE), 0);
  expectSameRun(b, 2, "after the resets");
  b.min_disparity = 3;
  expectSameRun(b, 3, "back to back");
  EXPECT_EQ(core_.busRead(reg::RUNS_DONE), 2);
}

// --- the RTL behind the FPGA backend, against the CPU backend ---

void expectEqualToCpu(const std::string& device, const cv::Mat& left, const cv::Mat& right, const MatcherOptions& o,
                      const std::string& what) {
  FpgaBackend fpga;
  ASSERT_TRUE(fpga.initialize({{"device", device}, {"fallback", "none"}, {"device_timeout", "60"}}).ok()) << what;
  ASSERT_TRUE(fpga.configure(o, {}).ok()) << what;
  CpuBackend cpu;
  ASSERT_TRUE(cpu.configure(o, {}).ok()) << what;
  MatchingEvidence a, b;
  const Status s = fpga.compute(left, right, &a);
  ASSERT_TRUE(s.ok()) << what << ": " << s.message();
  EXPECT_EQ(a.backend, "fpga") << what;
  ASSERT_TRUE(cpu.compute(left, right, &b).ok()) << what;
  expectSameEvidence(a, b, what);
}

TEST(RtlBackend, EqualsTheCpuBackendOnRandomPairs) {
  std::mt19937 rng(11);
  for (int i = 0; i < 6; ++i) {
    MatcherOptions o;
    o.window_size = 3 + 2 * static_cast<int>(rng() % 5);
    o.disparity_range = 1 + static_cast<int>(rng() % 48);
    o.min_disparity = static_cast<int>(rng() % 20) - 10;
    o.prefilter = rng() % 2 ? Prefilter::kSobelX : Prefilter::kNone;
    o.prefilter_cap = 1 + static_cast<int>(rng() % 63);
    o.subpixel = rng() % 2 ? Subpixel::kParabola : Subpixel::kOff;
    cv::Mat left, right;
    makePair(40 + static_cast<int>(rng() % 60), 20 + static_cast<int>(rng() % 20), static_cast<int>(rng() % 12), i,
             &left, &right);
    expectEqualToCpu("verilator", left, right, o, "random pair " + std::to_string(i));
  }
}

// A frame the driver cuts into bands: every band boundary as a single pass would give it;
// the frame's cycles (the RTL's CYCLES, band by band) within 2 % of the timing model's.
TEST(RtlBackend, BandBoundariesAndTheFramesCycles) {
  cv::Mat left, right;
  makePair(640, 240, 10, 5, &left, &right);
  MatcherOptions o;
  o.window_size = 9;
  o.disparity_range = 32;
  o.subpixel = Subpixel::kParabola;
  ASSERT_GE(planBands(640, 240, o).size(), 2u) << "640x240 with the neighbour costs takes bands";
  expectEqualToCpu("verilator", left, right, o, "640x240 in bands");
  uint64_t cycles[2] = {0, 0};
  const char* devices[2] = {"verilator", "model"};
  for (int d = 0; d < 2; ++d) {
    FpgaDriver driver;
    ASSERT_TRUE(driver.open(devices[d], 1.0).ok());
    MatchingEvidence evidence;
    std::string reason;
    FrameReport report;
    ASSERT_EQ(driver.match(left, right, o, 60.0, &evidence, &reason, &report), DeviceFault::kNone) << reason;
    cycles[d] = report.cycles;
  }
  std::printf("640x240/32/9x9 in bands: RTL %llu cycles, timing model %llu\n",
              static_cast<unsigned long long>(cycles[0]), static_cast<unsigned long long>(cycles[1]));
  EXPECT_NEAR(static_cast<double>(cycles[0]) / cycles[1], 1.0, 0.02);
}

cv::Mat grey(const cv::Mat& image) {
  cv::Mat buffer, g;
  EXPECT_TRUE(toGrey(image, image.channels() == 3 ? PixelEncoding::kBgr8 : PixelEncoding::kMono8, &buffer, &g).ok());
  return g.clone();
}

// Middlebury's Aloe (opencv-doc) at the thesis's setting, 352x288 / 32 / 7x7 plain SAD, and at
// the defaults (x-Sobel, 64 disparities, 9x9, subpixel) on a 320x240 crop.
TEST(RtlBackend, EqualsTheCpuBackendOnAloe) {
  testing_support::GroundTruthScene aloe;
  ASSERT_TRUE(testing_support::loadAloeScene(&aloe)) << "opencv-doc's Aloe pair (scripts/install_deps.sh)";
  cv::Mat left, right;
  cv::resize(grey(aloe.left), left, cv::Size(352, 288), 0, 0, cv::INTER_AREA);
  cv::resize(grey(aloe.right), right, cv::Size(352, 288), 0, 0, cv::INTER_AREA);
  MatcherOptions thesis;
  thesis.window_size = 7;
  thesis.disparity_range = 32;
  thesis.prefilter = Prefilter::kNone;
  thesis.subpixel = Subpixel::kOff;
  expectEqualToCpu("verilator", left, right, thesis, "Aloe 352x288/32/7x7");
  expectEqualToCpu("verilator", left(cv::Rect(16, 24, 320, 240)), right(cv::Rect(16, 24, 320, 240)),
                   MatcherOptions(), "Aloe 320x240, defaults");
}

// backend embedded_stereo/fpga on shm: an fpga_emulator process whose core is the RTL.
TEST(RtlBackend, TheEmulatorProcessRunsTheRtl) {
  testing_support::FpgaEmulatorProcess emulator("rtl");
  ASSERT_TRUE(emulator.start({"--core", "verilator"}));
  cv::Mat left, right;
  makePair(96, 48, 6, 9, &left, &right);
  MatcherOptions o;
  o.disparity_range = 24;
  o.window_size = 7;
  expectEqualToCpu(emulator.device(), left, right, o, "shm, --core verilator");
}

}  // namespace
}  // namespace embedded_stereo
