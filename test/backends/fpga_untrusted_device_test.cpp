// A device that lies (issue 21): one that computes garbage and checksums it correctly, matches
// input that changed in its memory, or reports nonsense cycle counts. The host decodes any
// result words without leaving its buffers (this file runs under ASan in the sanitizer net),
// refuses what no correct core gives, compares the device's input checksums with the upload,
// and recomputes a sample of pixels: every frame still comes out equal to the CPU backend's.
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <random>
#include <string>
#include <thread>
#include <vector>

#include <fcntl.h>
#include <sys/mman.h>
#include <unistd.h>

#include "fpga_emulator_process.h"
#include "fpga_evidence_checks.h"
#include "../support/test_data.h"
#include "embedded_stereo/backends/cpu_backend.h"
#include "embedded_stereo/backends/fpga_backend.h"
#include "../../src/backends/fpga/device_link.h"
#include "../../src/backends/fpga/fpga_driver.h"
#include "../../src/backends/fpga/sad_core_model.h"
#include "../../src/backends/fpga/sample_verifier.h"

namespace embedded_stereo {
namespace {

using namespace fpga;

MatcherOptions smallOptions() {
  MatcherOptions o;
  o.window_size = 7;
  o.disparity_range = 16;
  return o;
}

bool fromFallback(const std::string& backend) { return backend.rfind("cpu (fallback: ", 0) == 0; }

// A band the device model computed: its registers and its result words.
struct ModelBand {
  BandRegisters band;
  std::vector<uint16_t> sram;
};
ModelBand modelBand(int window, int min_disparity, int range, int prefilter, int result_words, unsigned seed) {
  ModelBand m;
  BandRegisters& b = m.band;
  b.width = 48;
  b.height = window + 4;
  b.stride = (b.width + 1) / 2;
  b.window = window;
  b.min_disparity = min_disparity;
  b.range = range;
  b.prefilter = prefilter;
  b.prefilter_cap = 31;
  b.output_first_row = window / 2;
  b.output_rows = 4;
  b.result_words = result_words;
  b.left_base = 0;
  b.right_base = b.inputWords();
  b.result_base = 2 * b.inputWords();
  m.sram.assign(b.result_base + b.resultWords(), 0);
  std::mt19937 rng(seed);
  for (uint32_t i = 0; i < 2 * b.inputWords(); ++i) m.sram[i] = static_cast<uint16_t>(rng() & 0x3F3F);
  SadCoreScratch scratch;
  runSadCore(b, m.sram.data(), &scratch);
  return m;
}
const uint16_t* resultRow(const ModelBand& m, int j) {
  return m.sram.data() + m.band.result_base + result::wordOffset(j, 0, m.band.result_words, m.band.width, 0);
}
bool plausible(const ModelBand& m, const uint16_t* row) {
  const BandRegisters& b = m.band;
  return checkResultRow(row, b.width, b.window, b.min_disparity, b.range, b.prefilter, b.prefilter_cap, b.result_words);
}

TEST(UntrustedDevice, RowsOfACorrectCoreArePlausible) {
  for (int prefilter : {0, 1}) {
    for (int words : {result::kWordsPerPixel, result::kWordsWithoutNeighbourCosts}) {
      for (int dmin : {-6, 0, 5}) {
        const ModelBand m = modelBand(5, dmin, 20, prefilter, words, 7 + dmin);
        for (int j = 0; j < m.band.output_rows; ++j) {
          EXPECT_TRUE(plausible(m, resultRow(m, j))) << "prefilter " << prefilter << " words " << words << " dmin "
                                                     << dmin << " row " << j;
        }
      }
    }
  }
}

// Each kind of lie, in one word of a correct row, is refused.
TEST(UntrustedDevice, EachImpossibleFieldIsRefused) {
  const ModelBand m = modelBand(5, 0, 20, 1, result::kWordsPerPixel, 3);
  const int W = m.band.width, r = 2;
  std::vector<uint16_t> row(resultRow(m, 1), resultRow(m, 1) + W * result::kWordsPerPixel);
  auto word = [&](std::vector<uint16_t>& v, int plane, int x) -> uint16_t& { return v[plane * W + x]; };
  const int x = 30;  // a pixel with a best (random texture: every pixel has one)
  ASSERT_NE(word(row, result::INDICES, x) & 0xFF, 0);
  const int best = word(row, result::INDICES, x) & 0xFF;
  struct Lie {
    const char* what;
    int plane, x;
    uint16_t value;
  };
  const std::vector<Lie> lies = {
      {"best index beyond RANGE", result::INDICES, x, static_cast<uint16_t>((word(row, 0, x) & 0xFF00) | 21)},
      {"second index beyond RANGE", result::INDICES, x, static_cast<uint16_t>((word(row, 0, x) & 0xFF) | (200 << 8))},
      {"second next to the best", result::INDICES, x, static_cast<uint16_t>(best | ((best + 1) << 8))},
      {"a best at a border pixel", result::INDICES, r - 1, 1},
      {"a best whose right window leaves the row", result::INDICES, r + 1, 20},
      {"right view beyond RANGE", result::RIGHT, x, 0xFF},
      {"unused bits of word 1", result::RIGHT, x, static_cast<uint16_t>(word(row, 1, x) | 0x8000)},
      {"best cost above the window's largest", result::BEST_COST, x, static_cast<uint16_t>(25 * 62 + 1)},
      {"second cost below the best", result::SECOND_COST, x, static_cast<uint16_t>(word(row, 2, x) - 1)},
      {"neighbour cost below the best", result::COST_MINUS, x, static_cast<uint16_t>(word(row, 2, x) - 1)},
      {"a cost without a best", result::BEST_COST, r - 1, 5},
  };
  ASSERT_GT(word(row, result::BEST_COST, x), 0);
  for (const Lie& lie : lies) {
    std::vector<uint16_t> v = row;
    word(v, lie.plane, lie.x) = lie.value;
    EXPECT_FALSE(plausible(m, v.data())) << lie.what;
  }
  EXPECT_TRUE(plausible(m, row.data())) << "the row itself";
}

// Any words at all: decoded without leaving the row (ASan watches), and random rows are refused.
TEST(UntrustedDevice, RandomWordsNeverCrashAndAreRefused) {
  std::mt19937 rng(11);
  int refused = 0, rows = 0;
  for (int n = 0; n < 2000; ++n) {
    const int W = 1 + static_cast<int>(rng() % 80), window = 3 + 2 * static_cast<int>(rng() % 5);
    const int words = rng() % 2 ? result::kWordsPerPixel : result::kWordsWithoutNeighbourCosts;
    std::vector<uint16_t> row(static_cast<size_t>(W) * words);
    for (uint16_t& w : row) w = static_cast<uint16_t>(rng());
    const int range = 1 + static_cast<int>(rng() % 128), dmin = static_cast<int>(rng() % 256) - 128;
    if (!checkResultRow(row.data(), W, window, dmin, range, static_cast<int>(rng() % 2), 31, words)) ++refused;
    ++rows;
  }
  EXPECT_EQ(refused, rows) << "a random row passed as a correct core's";
}

// Through the driver and the in-process model: garbage results under a valid checksum, input
// changed in device memory, nonsense CYCLES: each a fault of its own, never evidence.
TEST(UntrustedDevice, TheDriverNamesEachLie) {
  const struct {
    const char* device;
    DeviceFault fault;
  } cases[] = {{"model:garbage:1", DeviceFault::kImplausible},
               {"model:input:1", DeviceFault::kInputChecksum},
               {"model:cycles:1", DeviceFault::kImplausible},
               {"model", DeviceFault::kNone}};
  cv::Mat left, right;
  shiftedFrame(0, &left, &right);
  for (const auto& c : cases) {
    FpgaDriver driver;
    ASSERT_TRUE(driver.open(c.device, 1.0).ok()) << c.device;
    MatchingEvidence e;
    std::string reason;
    FrameReport report;
    EXPECT_EQ(driver.match(left, right, smallOptions(), 1.0, &e, &reason, &report), c.fault)
        << c.device << ": " << reason;
  }
}

// Through the backend: every frame equal to the CPU backend's; the lying frames come from the
// fallback and the status counts them by kind.
TEST(UntrustedDevice, EveryFrameComesOutEqualToTheCpusWhateverTheDeviceReturns) {
  const struct {
    const char* device;
    const char* fault_key;
    const char* reason;
  } cases[] = {{"model:garbage:2", "faults: implausible results", "fields out of range"},
               {"model:input:2", "faults: input checksum", "left input checksum"},
               {"model:cycles:2", "faults: implausible results", "the timing model gives"}};
  CpuBackend cpu;
  ASSERT_TRUE(cpu.configure(smallOptions()).ok());
  for (const auto& c : cases) {
    FpgaBackend fpga;
    ASSERT_TRUE(fpga.initialize({{"device", c.device}}).ok());
    ASSERT_TRUE(fpga.configure(smallOptions()).ok());
    for (int i = 0; i < 6; ++i) {
      cv::Mat left, right;
      shiftedFrame(i, &left, &right);
      MatchingEvidence a, b;
      ASSERT_TRUE(fpga.compute(left, right, &a).ok());
      ASSERT_TRUE(cpu.compute(left, right, &b).ok());
      EXPECT_EQ(cv::norm(a.disparity, b.disparity, cv::NORM_INF), 0) << c.device << " frame " << i;
      EXPECT_EQ(cv::norm(a.right_disparity, b.right_disparity, cv::NORM_INF), 0) << c.device << " frame " << i;
      EXPECT_EQ(fromFallback(a.backend), i % 2 == 1) << c.device << " frame " << i << ": " << a.backend;
      if (i % 2 == 1) {
        EXPECT_NE(a.backend.find(c.reason), std::string::npos) << a.backend;
      }
    }
    EXPECT_EQ(statusValue(fpga.status(), c.fault_key), "3") << c.device;
    EXPECT_EQ(statusValue(fpga.status(), "frames on the device"), "3") << c.device;
  }
}

// The sample: silent on the CPU's own evidence, and a frame wrong in 1 % of its pixels is
// caught (a fixed sequence of seeds: the same outcome every run).
TEST(UntrustedDevice, TheSampleFindsAFrameWrongInOnePercentOfItsPixels) {
  for (const Prefilter prefilter : {Prefilter::kNone, Prefilter::kSobelX}) {
    for (const int dmin : {-4, 0, 3}) {
      MatcherOptions o = smallOptions();
      o.prefilter = prefilter;
      o.min_disparity = dmin;
      CpuBackend cpu;
      ASSERT_TRUE(cpu.configure(o).ok());
      cv::Mat left, right;
      shiftedFrame(dmin + 4, &left, &right, 120, 160);
      MatchingEvidence e;
      ASSERT_TRUE(cpu.compute(left, right, &e).ok());
      SampleVerifier verifier;
      std::string reason;
      for (uint32_t seed = 0; seed < 5; ++seed) {
        EXPECT_EQ(verifier.verify(left, right, o, e, seed, 512, &reason), 0) << reason;
      }
      // 1 % of the pixels with a window inside the image, each wrong in one plane.
      const int r = o.window_size / 2;
      std::mt19937 rng(5);
      cv::Mat* planes[] = {&e.best_disparity, &e.second_disparity, &e.right_disparity, &e.disparity};
      const int pixels = (left.cols - 2 * r) * (left.rows - 2 * r) / 100;
      for (int n = 0; n < pixels; ++n) {
        const int x = r + static_cast<int>(rng() % (left.cols - 2 * r)), y = r + static_cast<int>(rng() % (left.rows - 2 * r));
        planes[rng() % 4]->at<int16_t>(y, x) += 1;
      }
      int caught = 0;
      for (uint32_t seed = 0; seed < 20; ++seed) caught += verifier.verify(left, right, o, e, seed, 512, &reason) > 0;
      EXPECT_GE(caught, 19) << "of 20 frames; the first: " << reason;
    }
  }
}

// The measurement, as a test: another process's worth of scribbling (16 random bytes
// every 0.5 ms into the SRAM the core uses) while a real fpga_emulator process serves the
// frames. Every frame must come out equal to the CPU backend's; the scribbles that landed are
// faults, never published.
TEST(UntrustedDevice, InputScribbledInDeviceMemoryIsAFaultNotAFrame) {
  testing_support::FpgaEmulatorProcess emulator("untrusted");
  ASSERT_TRUE(emulator.start());
  const std::string name = emulator.device().substr(4);
  const int fd = ::open(shmPath(name).c_str(), O_RDWR);
  ASSERT_GE(fd, 0);
  void* mapped = ::mmap(nullptr, kSramWords * 2, PROT_READ | PROT_WRITE, MAP_SHARED, fd, kRegisterWords * 2);
  ::close(fd);
  ASSERT_NE(mapped, MAP_FAILED);
  uint16_t* sram = static_cast<uint16_t*>(mapped);
  std::atomic<bool> stop{false};
  // The words the core's band of these frames covers: both inputs and the results.
  BandRegisters b;
  b.width = 96;
  b.height = 60;
  b.stride = 48;
  b.output_rows = 60;
  b.result_words = result::kWordsPerPixel;
  const uint32_t span = 2 * b.inputWords() + b.resultWords();
  std::thread scribbler([&] {
    std::mt19937 rng(1);
    while (!stop) {
      const uint32_t at = rng() % (span - 8);
      for (int i = 0; i < 8; ++i) reinterpret_cast<volatile uint16_t*>(sram)[at + i] = static_cast<uint16_t>(rng());
      std::this_thread::sleep_for(std::chrono::microseconds(500));
    }
  });
  FpgaBackend fpga;
  ASSERT_TRUE(fpga.initialize({{"device", emulator.device()}, {"device_timeout", "2"}}).ok());
  ASSERT_TRUE(fpga.configure(smallOptions()).ok());
  CpuBackend cpu;
  ASSERT_TRUE(cpu.configure(smallOptions()).ok());
  int frames = 0, fallback = 0;
  for (const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(2);
       std::chrono::steady_clock::now() < until || frames < 12; ++frames) {
    cv::Mat left, right;
    shiftedFrame(frames, &left, &right);
    MatchingEvidence a, c;
    ASSERT_TRUE(fpga.compute(left, right, &a).ok());
    ASSERT_TRUE(cpu.compute(left, right, &c).ok());
    EXPECT_EQ(cv::norm(a.disparity, c.disparity, cv::NORM_INF), 0) << "frame " << frames << " from " << a.backend;
    EXPECT_EQ(cv::norm(a.second_cost, c.second_cost, cv::NORM_INF), 0) << "frame " << frames << " from " << a.backend;
    EXPECT_EQ(cv::norm(a.right_disparity, c.right_disparity, cv::NORM_INF), 0) << "frame " << frames;
    fallback += fromFallback(a.backend);
  }
  stop = true;
  scribbler.join();
  ::munmap(mapped, kSramWords * 2);
  const BackendStatus s = fpga.status();
  const long caught = std::stol(statusValue(s, "faults: checksum")) + std::stol(statusValue(s, "faults: input checksum")) +
                      std::stol(statusValue(s, "faults: implausible results")) + std::stol(statusValue(s, "faults: verification"));
  std::printf("scribbled frames: %d of %d from the fallback (checksum %s, input checksum %s, implausible %s, "
              "verification %s)\n", fallback, frames, statusValue(s, "faults: checksum").c_str(),
              statusValue(s, "faults: input checksum").c_str(), statusValue(s, "faults: implausible results").c_str(),
              statusValue(s, "faults: verification").c_str());
  EXPECT_GT(caught, 0) << "no scribble landed in " << frames << " frames";
  EXPECT_EQ(caught, fallback);
}

}  // namespace
}  // namespace embedded_stereo
