// The FPGA device at register level (the in-process model link: the emulator's device and
// the driver's view of it): identity, reset, BUSY/DONE/ERROR, the interrupt, limits refused
// with their error codes, checksums and the cycle count of the timing model; and the band
// plan.
#include <gtest/gtest.h>

#include <algorithm>
#include <memory>
#include <numeric>
#include <random>
#include <vector>

#include "../../src/backends/fpga/device_emulator.h"
#include "../../src/backends/fpga/device_link.h"
#include "../../src/backends/fpga/fpga_driver.h"
#include "../../src/backends/fpga/timing_model.h"

namespace embedded_stereo {
namespace fpga {
namespace {

class FpgaDevice : public ::testing::Test {
 protected:
  void SetUp() override {
    ASSERT_TRUE(openDeviceLink("model", &link_).ok());
    m_ = link_->memory();
  }

  // A small valid band: 32x20 input rows of a ramp, window 5, 8 disparities.
  BandRegisters band() const {
    BandRegisters b;
    b.width = 32;
    b.height = 20;
    b.stride = 16;
    b.window = 5;
    b.min_disparity = 0;
    b.range = 8;
    b.prefilter = 1;
    b.prefilter_cap = 31;
    b.output_first_row = 3;
    b.output_rows = 14;
    b.left_base = 0;
    b.right_base = 1000;
    b.result_base = 2000;
    return b;
  }
  void fill(const BandRegisters& b) {
    for (uint32_t i = 0; i < b.inputWords(); ++i) {
      m_.sram[b.left_base + i] = static_cast<uint16_t>(i * 2654435761u >> 8);
      m_.sram[b.right_base + i] = static_cast<uint16_t>(i * 2246822519u >> 8);
    }
  }
  // Writes the band's registers and START (with or without IRQ_ENABLE); returns the wait.
  WaitResult start(const BandRegisters& b, bool irq = true, uint16_t frame_id = 0x41) {
    b.write(&m_);
    m_.write(reg::FRAME_ID, frame_id);
    m_.write(reg::CONTROL, bits::CONTROL_START | (irq ? bits::CONTROL_IRQ_ENABLE : 0));
    EXPECT_TRUE(link_->notifyControlWrite());
    return link_->waitInterrupt(0.01);
  }
  uint16_t errorCode() const { return (m_.read(reg::STATUS) & bits::STATUS_ERROR_CODE) >> bits::STATUS_ERROR_CODE_SHIFT; }

  std::unique_ptr<DeviceLink> link_;
  DeviceMemory m_;
};

TEST_F(FpgaDevice, PowersUpWithItsIdentityAndLimits) {
  EXPECT_EQ(m_.read(reg::IDENTITY_MAGIC), kMagic);
  EXPECT_EQ(m_.read(reg::IDENTITY_VERSION), kVersion);
  EXPECT_EQ(m_.read(reg::LIMIT_MAX_WIDTH), limits::kMaxWidth);
  EXPECT_EQ(m_.read(reg::LIMIT_MAX_RANGE), limits::kMaxRange);
  EXPECT_EQ(m_.read(reg::LIMIT_PARALLEL), limits::kParallelDisparities);
  EXPECT_EQ(m_.read(reg::LIMIT_WINDOWS), 0b111110) << "windows 3, 5, 7, 9, 11";
  const uint16_t caps = m_.read(reg::CAPABILITIES);
  EXPECT_TRUE(caps & bits::CAPABILITIES_PREFILTER_NONE);
  EXPECT_TRUE(caps & bits::CAPABILITIES_PREFILTER_XSOBEL);
  EXPECT_TRUE(caps & bits::CAPABILITIES_RIGHT_VIEW);
  EXPECT_EQ(m_.read(reg::STATUS), 0) << "idle";
}

TEST_F(FpgaDevice, RunsABandToDoneWithChecksumCyclesAndTheInterrupt) {
  const BandRegisters b = band();
  fill(b);
  ASSERT_EQ(start(b), WaitResult::kInterrupt);
  const uint16_t status = m_.read(reg::STATUS);
  EXPECT_TRUE(status & bits::STATUS_DONE);
  EXPECT_FALSE(status & (bits::STATUS_BUSY | bits::STATUS_ERROR));
  EXPECT_TRUE(status & bits::STATUS_IRQ_PENDING);
  EXPECT_EQ(m_.read(reg::RESULT_FRAME_ID), 0x41);
  EXPECT_EQ(m_.read(reg::RUNS_DONE), 1);
  EXPECT_EQ(m_.read(reg::CONTROL) & (bits::CONTROL_START | bits::CONTROL_RESET), 0) << "commands taken";
  Fletcher32 sum;
  for (uint32_t i = 0; i < b.resultWords(); ++i) sum.add(m_.sram[b.result_base + i]);
  EXPECT_EQ(m_.read32(reg::RESULT_CHECKSUM_LO), sum.value());
  EXPECT_EQ(m_.read32(reg::CYCLES_LO), runTiming(b).cycles);
  EXPECT_EQ(m_.sram[b.result_base + b.resultWords()], 0) << "nothing written past the results";
  // IRQ_ACK clears the pending interrupt, DONE stays.
  m_.write(reg::CONTROL, bits::CONTROL_IRQ_ACK | bits::CONTROL_IRQ_ENABLE);
  link_->notifyControlWrite();
  EXPECT_FALSE(m_.read(reg::STATUS) & bits::STATUS_IRQ_PENDING);
  EXPECT_TRUE(m_.read(reg::STATUS) & bits::STATUS_DONE);
  // Without IRQ_ENABLE the run ends without an interrupt: STATUS tells.
  EXPECT_EQ(start(b, false, 0x42), WaitResult::kTimeout);
  EXPECT_TRUE(m_.read(reg::STATUS) & bits::STATUS_DONE);
  EXPECT_EQ(m_.read(reg::RESULT_FRAME_ID), 0x42);
}

TEST_F(FpgaDevice, WithoutNeighbourCostsWritesTheFirstFourWordsOfEachRow) {
  BandRegisters b = band();
  fill(b);
  ASSERT_EQ(start(b), WaitResult::kInterrupt);
  const std::vector<uint16_t> full(m_.sram + b.result_base, m_.sram + b.result_base + b.resultWords());
  std::fill(m_.sram + b.result_base, m_.sram + b.result_base + b.resultWords(), 0);
  b.result_words = result::kWordsWithoutNeighbourCosts;
  ASSERT_EQ(start(b, true, 0x43), WaitResult::kInterrupt);
  ASSERT_TRUE(m_.read(reg::STATUS) & bits::STATUS_DONE);
  EXPECT_EQ(b.resultWords(), uint32_t(b.output_rows) * b.width * 4);
  Fletcher32 sum;
  for (int j = 0; j < b.output_rows; ++j) {
    for (int k = 0; k < 4; ++k) {
      for (int x = 0; x < b.width; ++x) {
        const uint16_t word = m_.sram[b.result_base + result::wordOffset(j, k, 4, b.width, x)];
        ASSERT_EQ(word, full[result::wordOffset(j, k, 6, b.width, x)]) << "row " << j << " word " << k << " x " << x;
        sum.add(word);
      }
    }
  }
  EXPECT_EQ(m_.read32(reg::RESULT_CHECKSUM_LO), sum.value());
  EXPECT_EQ(m_.sram[b.result_base + b.resultWords()], 0) << "nothing written past the results";
  EXPECT_LT(runTiming(b).bus_words, runTiming(band()).bus_words) << "fewer words on the bus";
}

// The minimum-SAD thresholds (thesis 6.6): result word 1 flags each pixel's best SAD below
// COST_LOW or above COST_HIGH, beside the right-view index it carries; no flag without a best;
// the defaults (0, 0xFFFF) flag nothing; the other words are unchanged.
TEST_F(FpgaDevice, FlagsBestCostsOutsideTheThresholds) {
  BandRegisters b = band();
  fill(b);
  ASSERT_EQ(start(b), WaitResult::kInterrupt);
  const std::vector<uint16_t> plain(m_.sram + b.result_base, m_.sram + b.result_base + b.resultWords());
  // thresholds at the quartiles of the best costs this band has
  std::vector<uint16_t> costs;
  for (int j = 0; j < b.output_rows; ++j) {
    for (int x = 0; x < b.width; ++x) {
      if (plain[result::wordOffset(j, result::INDICES, b.result_words, b.width, x)] & result::INDICES_BEST_INDEX) {
        costs.push_back(plain[result::wordOffset(j, result::BEST_COST, b.result_words, b.width, x)]);
      }
    }
  }
  ASSERT_GT(costs.size(), 100u);
  std::sort(costs.begin(), costs.end());
  b.cost_low = costs[costs.size() / 4];
  b.cost_high = costs[costs.size() * 3 / 4];
  ASSERT_LT(b.cost_low, b.cost_high);
  ASSERT_EQ(start(b, true, 0x44), WaitResult::kInterrupt);
  int below = 0, above = 0;
  for (int j = 0; j < b.output_rows; ++j) {
    for (int x = 0; x < b.width; ++x) {
      const auto at = [&](int k) { return result::wordOffset(j, k, b.result_words, b.width, x); };
      const uint16_t right = m_.sram[b.result_base + at(result::RIGHT)];
      const uint16_t cost = m_.sram[b.result_base + at(result::BEST_COST)];
      const bool best = (m_.sram[b.result_base + at(result::INDICES)] & result::INDICES_BEST_INDEX) != 0;
      EXPECT_EQ((right & result::RIGHT_BELOW_LOW) != 0, best && cost < b.cost_low) << "row " << j << " x " << x;
      EXPECT_EQ((right & result::RIGHT_ABOVE_HIGH) != 0, best && cost > b.cost_high) << "row " << j << " x " << x;
      EXPECT_EQ(right & result::RIGHT_RIGHT_INDEX, plain[at(result::RIGHT)]) << "the right view as without thresholds";
      for (int k : {result::INDICES, result::BEST_COST, result::SECOND_COST, result::COST_MINUS, result::COST_PLUS}) {
        EXPECT_EQ(m_.sram[b.result_base + at(k)], plain[at(k)]);
      }
      below += (right & result::RIGHT_BELOW_LOW) != 0;
      above += (right & result::RIGHT_ABOVE_HIGH) != 0;
    }
  }
  EXPECT_GT(below, 0);
  EXPECT_GT(above, 0);
  for (int j = 0, n = static_cast<int>(plain.size()); j < n; ++j) {
    if ((j / b.width) % b.result_words == result::RIGHT) {
      EXPECT_EQ(plain[j] & (result::RIGHT_BELOW_LOW | result::RIGHT_ABOVE_HIGH), 0) << "the defaults flag nothing";
    }
  }
  EXPECT_TRUE(m_.read(reg::CAPABILITIES) & bits::CAPABILITIES_COST_FLAGS);
}

TEST_F(FpgaDevice, RefusesWhatItCannotDoWithTheErrorCode) {
  struct Case { const char* what; void (*change)(BandRegisters*); uint16_t code; };
  const Case cases[] = {
      {"even window", [](BandRegisters* b) { b->window = 6; }, error::BAD_WINDOW},
      {"window 13", [](BandRegisters* b) { b->window = 13; b->output_first_row = 6; b->output_rows = 8; }, error::BAD_WINDOW},
      {"width 642", [](BandRegisters* b) { b->width = 642; b->stride = 321; }, error::BAD_GEOMETRY},
      {"stride too small", [](BandRegisters* b) { b->stride = 15; }, error::BAD_GEOMETRY},
      {"rows past the window", [](BandRegisters* b) { b->output_rows = 16; }, error::BAD_GEOMETRY},
      {"first row inside the window", [](BandRegisters* b) { b->output_first_row = 1; }, error::BAD_GEOMETRY},
      {"range 129", [](BandRegisters* b) { b->range = 129; }, error::BAD_RANGE},
      {"range 0", [](BandRegisters* b) { b->range = 0; }, error::BAD_RANGE},
      {"max disparity 256", [](BandRegisters* b) { b->min_disparity = 250; }, error::BAD_RANGE},
      {"min disparity -129", [](BandRegisters* b) { b->min_disparity = -129; }, error::BAD_RANGE},
      {"prefilter 2", [](BandRegisters* b) { b->prefilter = 2; }, error::BAD_PREFILTER},
      {"cap 64", [](BandRegisters* b) { b->prefilter_cap = 64; }, error::BAD_PREFILTER},
      {"results over the left band", [](BandRegisters* b) { b->result_base = 100; }, error::BAD_MEMORY},
      {"past the SRAM", [](BandRegisters* b) { b->result_base = kSramWords - 10; }, error::BAD_MEMORY},
      {"results past the SRAM", [](BandRegisters* b) { b->result_base = kSramWords - 14 * 32 * 6 + 1; }, error::BAD_MEMORY},
      {"5 result words", [](BandRegisters* b) { b->result_words = 5; }, error::BAD_RESULT_WORDS},
  };
  uint16_t failed = 0;
  for (const Case& c : cases) {
    BandRegisters b = band();
    c.change(&b);
    EXPECT_EQ(start(b), WaitResult::kInterrupt) << c.what << ": a refused run still interrupts";
    EXPECT_TRUE(m_.read(reg::STATUS) & bits::STATUS_ERROR) << c.what;
    EXPECT_FALSE(m_.read(reg::STATUS) & bits::STATUS_DONE) << c.what;
    EXPECT_EQ(errorCode(), c.code) << c.what;
    EXPECT_EQ(m_.read(reg::RUNS_FAILED), ++failed) << c.what;
  }
}

TEST_F(FpgaDevice, ResetClearsAHungCoreAndCountsItself) {
  std::unique_ptr<DeviceLink> hanging;
  ASSERT_TRUE(openDeviceLink("model:hang:1", &hanging).ok());
  DeviceMemory m = hanging->memory();
  const BandRegisters b = band();
  b.write(&m);
  m.write(reg::FRAME_ID, 1 << kFrameIdBandBits);
  m.write(reg::CONTROL, bits::CONTROL_START | bits::CONTROL_IRQ_ENABLE);
  hanging->notifyControlWrite();
  EXPECT_EQ(hanging->waitInterrupt(0.01), WaitResult::kTimeout);
  EXPECT_TRUE(m.read(reg::STATUS) & bits::STATUS_BUSY) << "hung: BUSY forever";
  m.write(reg::CONTROL, bits::CONTROL_START | bits::CONTROL_IRQ_ENABLE);  // ignored while busy
  hanging->notifyControlWrite();
  EXPECT_EQ(m.read(reg::RUNS_DONE), 0);
  m.write(reg::CONTROL, bits::CONTROL_RESET);
  hanging->notifyControlWrite();
  EXPECT_EQ(m.read(reg::STATUS), 0);
  EXPECT_EQ(m.read(reg::RESETS), 1);
  EXPECT_EQ(m.read(reg::CONTROL), 0);
}

TEST_F(FpgaDevice, TheDriverRefusesAWrongIdentity) {
  FpgaDriver driver;
  Status s = driver.open("model:identity", 0.1);
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.message().find("is not the stereo core"), std::string::npos) << s.message();
  EXPECT_TRUE(driver.open("model", 0.1).ok());
  s = driver.open("usb:0", 0.1);
  EXPECT_NE(s.message().find("use uio:/dev/uioN, shm:NAME, model or verilator"), std::string::npos) << s.message();
  s = driver.open("shm:embedded_stereo_nobody_serves_this", 0.1);
  EXPECT_NE(s.message().find("no fpga_emulator serves"), std::string::npos) << s.message();
  s = driver.open("model:melt:3", 0.1);
  EXPECT_NE(s.message().find("use hang:N"), std::string::npos) << s.message();
}

TEST(FpgaChecksum, IsFletcher32) {
  // Fletcher-32 test vectors over the little-endian 16-bit words of ASCII strings.
  auto of = [](const std::string& text) {
    Fletcher32 sum;
    for (size_t i = 0; i < text.size(); i += 2) {
      sum.add(static_cast<uint16_t>(static_cast<uint8_t>(text[i]) |
                                    (i + 1 < text.size() ? static_cast<uint8_t>(text[i + 1]) << 8 : 0)));
    }
    return sum.value();
  };
  EXPECT_EQ(of("abcde"), 0xF04FC729u);
  EXPECT_EQ(of("abcdef"), 0x56502D2Au);
  EXPECT_EQ(of("abcdefgh"), 0xEBE19591u);
  Fletcher32 many;
  for (int i = 0; i < 100000; ++i) many.add(0xFFFF);  // long runs stay exact (folding)
  EXPECT_EQ(many.value(), 0u);
}

TEST(FpgaChecksum, RunsGiveWhatWordsGive) {
  // Runs of every length around the vector blocks, after any number of single words, all
  // ones (the largest sums) and random words; the copying form copies what it sums.
  std::mt19937 rng(7);
  std::vector<uint16_t> words(9000), copy(9000);
  for (int trial = 0; trial < 40; ++trial) {
    for (auto& w : words) w = trial % 4 == 0 ? 0xFFFF : static_cast<uint16_t>(rng());
    const size_t head = rng() % 400, count = trial < 8 ? 2048 * (trial % 4) + trial : rng() % (words.size() - head);
    Fletcher32 one, run, copying;
    for (size_t i = 0; i < head + count; ++i) one.add(words[i]);
    for (size_t i = 0; i < head; ++i) run.add(words[i]), copying.add(words[i]);
    run.add(words.data() + head, count);
    std::fill(copy.begin(), copy.end(), 0);
    copying.addCopying(words.data() + head, count, copy.data());
    EXPECT_EQ(run.value(), one.value()) << "head " << head << " count " << count;
    EXPECT_EQ(copying.value(), one.value()) << "head " << head << " count " << count;
    EXPECT_TRUE(std::equal(words.begin() + head, words.begin() + head + count, copy.begin()));
    EXPECT_EQ(copy[count], 0) << "nothing copied past the run";
  }
}

TEST(FpgaBands, CoverEveryRowOnceAndFitTheSram) {
  for (const cv::Size size : {cv::Size(640, 480), cv::Size(352, 288), cv::Size(33, 21), cv::Size(640, 4096)}) {
    for (int window : {3, 7, 11}) {
      for (bool prefilter : {false, true}) {
        for (int result_words : {4, 6}) {
        const std::vector<Band> bands = planBands(size.width, size.height, window, prefilter, result_words);
        const int r = window / 2, context = r + prefilter;
        ASSERT_FALSE(bands.empty());
        int next = r;
        for (const Band& b : bands) {
          SCOPED_TRACE(std::to_string(size.width) + "x" + std::to_string(size.height) + " window " +
                       std::to_string(window));
          EXPECT_EQ(b.output_first, next) << "no gap, no overlap";
          next = b.output_first + b.output_rows;
          EXPECT_EQ(b.input_first, std::max(b.output_first - context, 0));
          EXPECT_EQ(b.input_first + b.input_rows, std::min(next + context, size.height));
          const uint64_t words = 2ull * b.input_rows * ((size.width + 1) / 2) +
                                 uint64_t(b.output_rows) * size.width * result_words;
          EXPECT_LE(words, kSramWords);
        }
        EXPECT_EQ(next, size.height - r) << "every row a window fits";
        }
      }
    }
  }
  EXPECT_TRUE(planBands(10, 4, 5, false, 6).empty());
  EXPECT_EQ(planBands(640, 480, 9, true, 6).size(), 5u) << "at most 115 rows a band at 640 wide";
  EXPECT_EQ(planBands(640, 480, 9, false, 4).size(), 3u) << "at most 162 rows without neighbour costs";
  EXPECT_EQ(planBands(352, 288, 7, false, 4).size(), 1u) << "the thesis's setting in one band";
}

}  // namespace
}  // namespace fpga
}  // namespace embedded_stereo
