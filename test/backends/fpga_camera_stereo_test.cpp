// The FPGA's cameras matched where they lie (issue 21: cameras straight into the core): the
// camera interfaces' line checksums, a pair held in its frame buffer matched by the core in the
// compact mode with nothing uploaded, bit for bit the CPU backend + confidence filter on the
// same images (device model and RTL), fewer bus words than the upload, and the device's faults:
// results that lie come from the fallback, a frame buffer scribbled on is caught and never
// published.
#include <gtest/gtest.h>

#include <opencv2/imgcodecs.hpp>

#include <cstdlib>
#include <numeric>
#include <random>
#include <string>
#include <vector>

#include <unistd.h>

#include "fpga_evidence_checks.h"
#include "../../src/backends/fpga/fpga_camera.h"
#include "../../src/backends/fpga/fpga_camera_stereo.h"
#include "../../src/backends/fpga/fpga_driver.h"
#include "../../src/backends/fpga/pixel_words.h"
#include "../../src/backends/fpga/timing_model.h"

namespace embedded_stereo {
namespace {

using namespace fpga;

// `count` textured pairs (makePair(), shifts 5 + k) of an odd width as the cameras' files.
class PairFiles {
 public:
  PairFiles(int count, int width, int height)
      : dir_("/tmp/embedded_stereo_camera_stereo_" + std::to_string(::getpid())) {
    std::system(("mkdir -p " + dir_).c_str());
    for (int k = 0; k < count; ++k) {
      cv::Mat l, r;
      makePair(width, height, 5 + k, 300 + k, &l, &r);
      left.push_back(l);
      right.push_back(r);
      cv::imwrite(dir_ + "/left_" + std::to_string(k) + ".png", l);
      cv::imwrite(dir_ + "/right_" + std::to_string(k) + ".png", r);
    }
  }
  ~PairFiles() { std::system(("rm -rf " + dir_).c_str()); }
  std::string cameras() const { return "camera-left:" + dir_ + "/left_*.png,camera-right:" + dir_ + "/right_*.png"; }
  // Opens `stereo` on `device` ("model:", "verilator:", with faults: "model:garbage:2,") with
  // these files as its cameras.
  Status open(const std::string& device, const MatcherOptions& o, const ConfidenceOptions& checks,
              FpgaCameraStereo* stereo, double device_timeout = 1.0) const {
    CameraStereoSettings settings;
    settings.device = device + cameras();
    settings.width = left[0].cols;
    settings.height = left[0].rows;
    settings.device_timeout = device_timeout;
    return stereo->open(settings, o, checks);
  }
  std::vector<cv::Mat> left, right;

 private:
  std::string dir_;
};

MatcherOptions cameraOptions() {
  MatcherOptions o;  // the defaults' x-Sobel and equiangular subpixel
  o.window_size = 7;
  o.disparity_range = 24;
  return o;
}

// Which of the files' pairs `left` is (-1: none).
int whichPair(const PairFiles& files, const cv::Mat& left) {
  for (size_t k = 0; k < files.left.size(); ++k)
    if (cv::countNonZero(files.left[k] != left) == 0) return static_cast<int>(k);
  return -1;
}

TEST(FpgaCameraStereo, FletcherOfARunAppendsAsItsWordsWould) {
  std::mt19937 rng(7);
  for (int trial = 0; trial < 50; ++trial) {
    std::vector<uint16_t> words(rng() % 3000);
    for (uint16_t& w : words) w = static_cast<uint16_t>(rng() % 4 == 0 ? 0xFFFF : rng());
    const size_t cut = words.empty() ? 0 : rng() % words.size();
    Fletcher32 whole, head, tail;
    whole.add(words.data(), words.size());
    head.add(words.data(), cut);
    tail.add(words.data() + cut, words.size() - cut);
    head.addSummed(tail.value(), words.size() - cut);
    EXPECT_EQ(head.value(), whole.value()) << words.size() << " words cut at " << cut;
  }
}

TEST(FpgaCameraStereo, TheCamerasWriteEachLinesChecksumAfterTheFrame) {
  const PairFiles files(1, 97, 40);
  FpgaCamera camera;
  ASSERT_TRUE(camera.open("model:" + files.cameras(), 1.0).ok());
  ASSERT_TRUE(camera.configure(97, 40).ok());
  EXPECT_EQ(camera.layout().frame_words, 49u * 40 + 2 * 40) << "pixel words, then two words a line";
  ASSERT_TRUE(camera.start().ok());
  CameraPair pair;
  FramePair frames;
  ASSERT_TRUE(camera.holdPair(5.0, &pair, &frames).ok());
  DeviceMemory m = camera.link()->memory();
  std::vector<uint16_t> packed(49);
  for (int v = 0; v < 2; ++v) {
    for (int y = 0; y < 40; ++y) {
      packRow((v == 0 ? files.left[0] : files.right[0]).ptr<uint8_t>(y), 97, packed.data());
      Fletcher32 sum;
      sum.add(packed.data(), packed.size());
      EXPECT_EQ(frames.lineChecksum(m, v, y), sum.value()) << "view " << v << " line " << y;
    }
  }
  // A word of the held left frame changed: the read-out says which line no longer matches.
  m.sram[frames.base[0] + 10 * 49 + 3] ^= 0x0100;
  cv::Mat l, r;
  const Status s = camera.copyHeld(&l, &r);
  EXPECT_FALSE(s.ok());
  EXPECT_NE(s.message().find("left frame"), std::string::npos) << s.message();
  EXPECT_NE(s.message().find("line 10"), std::string::npos) << s.message();
  EXPECT_TRUE(camera.releaseHeld().ok());
}

TEST(FpgaCameraStereo, AHeldPairIsMatchedWhereItLiesAsTheCpuMatchesIt) {
  const PairFiles files(2, 97, 48);
  const MatcherOptions o = cameraOptions();
  const ConfidenceOptions checks;  // the defaults' left-right and uniqueness checks
  FpgaCameraStereo stereo;
  ASSERT_TRUE(files.open("model:", o, checks, &stereo).ok());
  std::vector<cv::Mat> expected;
  for (size_t k = 0; k < files.left.size(); ++k) expected.push_back(cpuDisparity(files.left[k], files.right[k], o, checks));
  int seen[2] = {0, 0};
  for (int i = 0; i < 6; ++i) {
    CameraStereoFrame f;
    ASSERT_TRUE(stereo.next(5.0, true, &f).ok()) << "pair " << i;
    EXPECT_EQ(f.producer, "fpga (compact, in place)");
    const int k = whichPair(files, f.left);
    EXPECT_TRUE(f.images);
    ASSERT_GE(k, 0) << "the images read out are the cameras'";
    EXPECT_EQ(cv::countNonZero(files.right[k] != f.right), 0);
    ++seen[k];
    std::string first;
    EXPECT_EQ(differences(f.disparity, expected[k], &first), 0) << "pair " << i << ": " << first;
  }
  EXPECT_GT(seen[0], 0);
  EXPECT_GT(seen[1], 0);
  EXPECT_EQ(stereo.counters().pairs_device, 6);
  EXPECT_EQ(stereo.counters().pairs_fallback, 0);
}

TEST(FpgaCameraStereo, WithoutTheImagesOnlyTheResultsAndTheSampleCrossTheBus) {
  const int W = 97, H = 48;
  const PairFiles files(1, W, H);
  const MatcherOptions o = cameraOptions();
  const ConfidenceOptions checks;
  FpgaCameraStereo stereo;
  ASSERT_TRUE(files.open("model:", o, checks, &stereo).ok());
  const cv::Mat expected = cpuDisparity(files.left[0], files.right[0], o, checks);
  // The bus words the in-place bands take: results, registers, both frames' line checksums,
  // and the sample's block of rows (4 output rows and the 3 + 1 rows either side, both views);
  // the bands as the overlap plans them (the model has CAPABILITIES.OVERLAP), each band's
  // results but the last read back while the next runs.
  const CameraLayout layout = stereo.camera().layout();
  const CompactChecks c = compactChecksOf(checks);
  uint64_t expected_words = 2ull * H * camera::kLineChecksumWords + 2ull * (4 + 2 * 4) * (rowWords(W) + 2);
  FramePair frames = layout.pair(0);
  const std::vector<Band> bands = planBandsInPlace(W, H, o.window_size, true, result::kCompactWords, layout.base, true);
  ASSERT_GT(bands.size(), 1u) << "the overlap wants more than one band";
  std::vector<uint64_t> read_words, cycles;
  for (const Band& band : bands) {
    const RunTiming t = runTiming(bandRegisters(band, W, o, &c, &frames), limits::kParallelDisparities, false);
    expected_words += t.bus_words;
    read_words.push_back(static_cast<uint64_t>(band.output_rows) * W);
    cycles.push_back(t.cycles);
  }
  const uint64_t hidden = hiddenBusWords(read_words, cycles);
  EXPECT_EQ(hidden, std::accumulate(read_words.begin(), read_words.end() - 1, uint64_t(0)))
      << "every band's read-back but the last's fits in the next band's run";
  const uint64_t upload_words = 2ull * rowWords(W) * H;
  for (int i = 0; i < 3; ++i) {
    CameraStereoFrame f;
    ASSERT_TRUE(stereo.next(5.0, false, &f).ok());
    EXPECT_EQ(f.producer, "fpga (compact, in place)");
    EXPECT_FALSE(f.images) << "no images asked for, none read";
    EXPECT_TRUE(f.left.empty());
    std::string first;
    EXPECT_EQ(differences(f.disparity, expected, &first), 0) << first;
    EXPECT_EQ(f.report.bus_words, expected_words);
    EXPECT_EQ(f.report.hidden_bus_words, hidden);
    EXPECT_EQ(f.report.bands, static_cast<int>(bands.size()));
    EXPECT_LT(f.report.bus_words, W * (H - 6) + upload_words / 2)
        << "the results and less than half an upload's words beside them";
    EXPECT_GT(f.report.cycles, 0u);
  }
}

TEST(FpgaCameraStereo, TheRtlCoreMatchesInPlaceAsTheCpuDoes) {
  const PairFiles files(1, 64, 24);
  MatcherOptions o = cameraOptions();
  o.window_size = 5;
  o.disparity_range = 16;
  ConfidenceOptions checks;
  checks.cost_threshold_check = true;
  checks.cost_low = 1.0;
  checks.cost_high = 60.0;
  FpgaCameraStereo stereo;
  ASSERT_TRUE(files.open("verilator:", o, checks, &stereo, 60).ok());
  CameraStereoFrame f;
  ASSERT_TRUE(stereo.next(30.0, false, &f).ok());
  EXPECT_EQ(f.producer, "fpga (compact, in place)");
  std::string first;
  EXPECT_EQ(differences(f.disparity, cpuDisparity(files.left[0], files.right[0], o, checks), &first), 0) << first;
}

TEST(FpgaCameraStereo, ADeviceThatLiesCostsNoPair) {
  const PairFiles files(1, 97, 48);
  const MatcherOptions o = cameraOptions();
  const ConfidenceOptions checks;
  FpgaCameraStereo stereo;
  ASSERT_TRUE(files.open("model:garbage:2,", o, checks, &stereo).ok());
  const cv::Mat expected = cpuDisparity(files.left[0], files.right[0], o, checks);
  int fallback = 0;
  for (int i = 0; i < 6; ++i) {
    CameraStereoFrame f;
    ASSERT_TRUE(stereo.next(5.0, false, &f).ok()) << "pair " << i;
    const bool from_fallback = f.producer.rfind("cpu (fallback: ", 0) == 0;
    if (from_fallback) ++fallback;
    EXPECT_EQ(f.images, from_fallback) << "the fallback reads the pair out; the device's pairs are not";
    std::string first;
    EXPECT_EQ(differences(f.disparity, expected, &first), 0) << f.producer << ": " << first;
  }
  EXPECT_EQ(fallback, 3) << "every second device frame lied";
  EXPECT_EQ(stereo.counters().pairs_fallback, 3);
  EXPECT_EQ(stereo.counters().faults[static_cast<int>(DeviceFault::kImplausible)] +
                stereo.counters().faults[static_cast<int>(DeviceFault::kVerification)],
            3);
}

TEST(FpgaCameraStereo, AFrameBufferScribbledOnIsCaughtAndThePairNeverPublished) {
  // input:3: the device's SRAM disturbed under every third band, in the held frame itself.
  const PairFiles files(1, 97, 48);
  const MatcherOptions o = cameraOptions();
  const ConfidenceOptions checks;
  FpgaCameraStereo stereo;
  ASSERT_TRUE(files.open("model:input:3,", o, checks, &stereo).ok());
  const cv::Mat expected = cpuDisparity(files.left[0], files.right[0], o, checks);
  int lost = 0;
  for (int i = 0; i < 6; ++i) {
    CameraStereoFrame f;
    const Status s = stereo.next(5.0, false, &f);
    if (!s.ok()) {
      ++lost;
      EXPECT_NE(s.message().find("input checksum"), std::string::npos) << s.message();
      EXPECT_NE(s.message().find("no longer holds what the camera wrote"), std::string::npos) << s.message();
      continue;
    }
    std::string first;
    EXPECT_EQ(differences(f.disparity, expected, &first), 0) << f.producer << ": " << first;
  }
  EXPECT_EQ(lost, 2);
  EXPECT_EQ(stereo.counters().faults[static_cast<int>(DeviceFault::kInputChecksum)], 2);
}

}  // namespace
}  // namespace embedded_stereo
