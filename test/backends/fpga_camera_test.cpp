// The FPGA's camera interfaces (registers CAMERA_*): the device model's registers, refusals
// and double buffering at register level; the camera driver (FpgaCamera) through the
// in-process model (its clock virtual: stamps exact) and through a real fpga_emulator
// process: frames read back equal to what the cameras were fed (image files, the test
// pattern), stamps at the rate, the constructed skew measured, faults as clear errors.
#include <gtest/gtest.h>

#include <cstdlib>
#include <memory>
#include <string>
#include <vector>

#include <opencv2/imgcodecs.hpp>

#include "../support/test_data.h"
#include "../../src/backends/fpga/camera_feed.h"
#include "../../src/backends/fpga/device_link.h"
#include "../../src/backends/fpga/fpga_camera.h"
#include "../../src/backends/fpga/fpga_driver.h"
#include "fpga_emulator_process.h"

namespace embedded_stereo {
namespace fpga {
namespace {

bool equal(const cv::Mat& a, const cv::Mat& b) {
  return a.size() == b.size() && a.type() == b.type() && cv::countNonZero(a != b) == 0;
}
// Which of the files' pairs `left` and `right` are (-1: none, or the views of different pairs).
int fileIndex(const std::vector<cv::Mat>& lefts, const std::vector<cv::Mat>& rights, const cv::Mat& left,
              const cv::Mat& right) {
  for (size_t i = 0; i < lefts.size(); ++i) {
    if (equal(left, lefts[i])) return equal(right, rights[i]) ? static_cast<int>(i) : -1;
  }
  return -1;
}
bool contains(const Status& s, const std::string& text) { return s.message().find(text) != std::string::npos; }
uint16_t cameraError(const DeviceMemory& m) {
  return (m.read(reg::CAMERA_STATUS) & bits::CAMERA_STATUS_ERROR_CODE) >> bits::CAMERA_STATUS_ERROR_CODE_SHIFT;
}

// Grey PNG pairs of odd size (rows of 19 words, the last holding one pixel) in a folder of
// their own: left_K.png, right_K.png.
class CameraFiles {
 public:
  CameraFiles(int count, cv::Size size) : dir_("/tmp/embedded_stereo_camera_files_" + std::to_string(::getpid())) {
    std::system(("mkdir -p " + dir_).c_str());
    for (int k = 0; k < count; ++k) {
      left.push_back(testing_support::randomImage(size.height, size.width, CV_8UC1, 10 + k));
      right.push_back(testing_support::randomImage(size.height, size.width, CV_8UC1, 50 + k));
      cv::imwrite(dir_ + "/left_" + std::to_string(k) + ".png", left.back());
      cv::imwrite(dir_ + "/right_" + std::to_string(k) + ".png", right.back());
    }
  }
  ~CameraFiles() { std::system(("rm -rf " + dir_).c_str()); }
  std::string leftGlob() const { return dir_ + "/left_*.png"; }
  std::string rightGlob() const { return dir_ + "/right_*.png"; }
  std::vector<cv::Mat> left, right;

 private:
  std::string dir_;
};

TEST(FpgaCameraDevice, SaysWhetherItHasCamerasAndItsLimits) {
  std::unique_ptr<DeviceLink> link;
  ASSERT_TRUE(openDeviceLink("model", &link).ok());
  DeviceMemory m = link->memory();
  EXPECT_TRUE(m.read(reg::CAPABILITIES) & bits::CAPABILITIES_CAMERA_LEFT);
  EXPECT_TRUE(m.read(reg::CAPABILITIES) & bits::CAPABILITIES_CAMERA_RIGHT);
  EXPECT_TRUE(m.read(reg::CAPABILITIES) & bits::CAPABILITIES_NEIGHBOUR_COSTS) << "the core's bits unchanged";
  EXPECT_EQ(m.read(reg::LIMIT_CAMERA_MAX_WIDTH), 640);
  EXPECT_EQ(m.read(reg::LIMIT_CAMERA_MAX_HEIGHT), 480);
  EXPECT_EQ(m.read(reg::CAMERA_STATUS), 0);
  EXPECT_EQ(m.read(reg::CAMERA_BUFFERS), 0) << "the SRAM is the core's at power-up";

  ASSERT_TRUE(openDeviceLink("model:cameras:none", &link).ok());
  m = link->memory();
  EXPECT_EQ(m.read(reg::CAPABILITIES) & (bits::CAPABILITIES_CAMERA_LEFT | bits::CAPABILITIES_CAMERA_RIGHT), 0);
  m.write(reg::CAMERA_WIDTH, 64);
  m.write(reg::CAMERA_HEIGHT, 48);
  m.write(reg::CAMERA_BUFFERS, 1);
  m.write(reg::CAMERA_CONTROL, bits::CAMERA_CONTROL_START | bits::CAMERA_CONTROL_IRQ_ENABLE);
  link->notifyControlWrite();
  EXPECT_EQ(link->waitCameraInterrupt(0.01), WaitResult::kInterrupt) << "a refused START interrupts";
  EXPECT_TRUE(m.read(reg::CAMERA_STATUS) & bits::CAMERA_STATUS_ERROR);
  EXPECT_EQ(cameraError(m), error::NO_CAMERA);
  EXPECT_EQ(m.read(reg::CAMERA_ERRORS), 1);

  FpgaCamera camera;
  Status s = camera.open("model:cameras:none", 0.5);
  EXPECT_FALSE(s.ok());
  EXPECT_TRUE(contains(s, "has no stereo camera interfaces")) << s.message();
  s = openDeviceLink("model:camera-rate:100", &link);
  EXPECT_TRUE(contains(s, "the cameras run at 1..50 frames per second")) << s.message();
  s = openDeviceLink("model:camera-skew-us:20000", &link);
  EXPECT_TRUE(contains(s, "must stay under a third of the frame period")) << s.message();
  s = openDeviceLink("model:camera-left:/nonexistent/*.png,camera-right:/nonexistent/*.png", &link);
  EXPECT_TRUE(contains(s, "matches no file")) << s.message();
}

TEST(FpgaCameraDevice, RefusesFrameBuffersBeyondTheSramAndGeometryBeyondItsLimits) {
  std::unique_ptr<DeviceLink> link;
  ASSERT_TRUE(openDeviceLink("model", &link).ok());
  DeviceMemory m = link->memory();
  struct Case { int width, height, buffers; uint32_t base; uint16_t code; };
  const Case cases[] = {
      {640, 480, 2, 0, error::BAD_MEMORY},                 // 618240 words: double buffering does not fit
      {640, 480, 1, kSramWords - 309120 + 1, error::BAD_MEMORY},
      {641, 480, 1, 0, error::BAD_GEOMETRY},
      {640, 481, 1, 0, error::BAD_GEOMETRY},
      {64, 48, 3, 0, error::BAD_GEOMETRY},
      {64, 48, 0, 0, error::BAD_GEOMETRY},
  };
  for (const Case& c : cases) {
    m.write(reg::CAMERA_WIDTH, c.width);
    m.write(reg::CAMERA_HEIGHT, c.height);
    m.write(reg::CAMERA_BUFFERS, c.buffers);
    m.write32(reg::CAMERA_BASE_LO, c.base);
    m.write(reg::CAMERA_CONTROL, bits::CAMERA_CONTROL_START);
    link->notifyControlWrite();
    EXPECT_EQ(cameraError(m), c.code) << c.width << "x" << c.height << " x " << c.buffers;
    EXPECT_FALSE(m.read(reg::CAMERA_STATUS) & bits::CAMERA_STATUS_RUNNING);
  }
  m.write(reg::CAMERA_FORMAT, 1);
  m.write(reg::CAMERA_BUFFERS, 1);
  m.write(reg::CAMERA_WIDTH, 64);
  m.write(reg::CAMERA_CONTROL, bits::CAMERA_CONTROL_START);
  link->notifyControlWrite();
  EXPECT_EQ(cameraError(m), error::BAD_CAMERA_FORMAT);
  m.write(reg::CAMERA_FORMAT, 0);
  m.write(reg::CAMERA_CONTROL, bits::CAMERA_CONTROL_START);
  link->notifyControlWrite();
  EXPECT_TRUE(m.read(reg::CAMERA_STATUS) & bits::CAMERA_STATUS_RUNNING) << "a size that fits runs";
  EXPECT_FALSE(m.read(reg::CAMERA_STATUS) & bits::CAMERA_STATUS_ERROR) << "START clears the last error";

  // The driver says why, before the device would refuse.
  FpgaCamera camera;
  ASSERT_TRUE(camera.open("model", 0.5).ok());
  Status s = camera.configure(640, 480, 2);
  EXPECT_TRUE(contains(s, "640x480 double buffered need 618240 SRAM words, the SRAM has 524288")) << s.message();
  EXPECT_TRUE(contains(s, "at most 640x407")) << s.message();
  s = camera.configure(700, 480);
  EXPECT_TRUE(contains(s, "take 16..640 x 16..480")) << s.message();
  ASSERT_TRUE(camera.configure(640, 480).ok());
  EXPECT_EQ(camera.layout().buffers, 1) << "640x480: single buffered";
  EXPECT_EQ(camera.layout().base, kSramWords - 2 * 154560u) << "at the top of the SRAM";
  ASSERT_TRUE(camera.configure(352, 288).ok());
  EXPECT_EQ(camera.layout().buffers, 2) << "352x288: double buffered";
  EXPECT_EQ(camera.layout().base, kSramWords - 4 * 51264u);
  ASSERT_TRUE(camera.configure(640, 407).ok());
  EXPECT_EQ(camera.layout().buffers, 2) << "the largest 640-wide frame that double-buffers";
}

TEST(FpgaCameraDevice, DoubleBuffersAndDropsPairsWhileTheHostHoldsBoth) {
  std::unique_ptr<DeviceLink> link;
  ASSERT_TRUE(openDeviceLink("model:camera-rate:25", &link).ok());
  DeviceMemory m = link->memory();
  m.write(reg::CAMERA_WIDTH, 32);
  m.write(reg::CAMERA_HEIGHT, 16);
  m.write(reg::CAMERA_BUFFERS, 2);
  m.write32(reg::CAMERA_BASE_LO, 1000);
  m.write(reg::CAMERA_CONTROL, bits::CAMERA_CONTROL_START | bits::CAMERA_CONTROL_IRQ_ENABLE);
  link->notifyControlWrite();
  ASSERT_EQ(link->waitCameraInterrupt(0.1), WaitResult::kInterrupt);
  EXPECT_EQ(m.read(reg::CAMERA_STATUS) & 0xFF, bits::CAMERA_STATUS_RUNNING | bits::CAMERA_STATUS_READY_0);
  ASSERT_EQ(link->waitCameraInterrupt(0.1), WaitResult::kInterrupt);
  EXPECT_EQ(m.read(reg::CAMERA_STATUS) & 0xFF, bits::CAMERA_STATUS_RUNNING | bits::CAMERA_STATUS_READY_0 |
                                                   bits::CAMERA_STATUS_READY_1 | bits::CAMERA_STATUS_NEWEST);
  EXPECT_EQ(m.read32(reg::CAMERA_LEFT_STAMP_1_LO) - m.read32(reg::CAMERA_LEFT_STAMP_0_LO), 2000000u) << "25 Hz";
  // Both held: 0.2 s of frames (5 pairs) go nowhere, counted; nothing is overwritten.
  cv::Mat pattern;
  renderTestPattern(0, 0, 32, 16, &pattern);
  EXPECT_EQ(link->waitCameraInterrupt(0.2), WaitResult::kTimeout);
  EXPECT_EQ(m.read(reg::CAMERA_PAIRS_DROPPED), 5);
  EXPECT_EQ(m.read(reg::CAMERA_FRAME_COUNT), 2);
  EXPECT_EQ(m.sram[1000 + 17], pattern.at<uint8_t>(1, 2) | pattern.at<uint8_t>(1, 3) << 8) << "buffer 0 kept";
  // Released: the next pair goes into buffer 0, numbered 2, from camera frame 7.
  m.write(reg::CAMERA_CONTROL, bits::CAMERA_CONTROL_RELEASE_0 | bits::CAMERA_CONTROL_IRQ_ENABLE);
  link->notifyControlWrite();
  ASSERT_EQ(link->waitCameraInterrupt(0.1), WaitResult::kInterrupt);
  EXPECT_EQ(m.read(reg::CAMERA_SEQUENCE_0), 2);
  EXPECT_EQ(m.read(reg::CAMERA_STATUS) & bits::CAMERA_STATUS_NEWEST, 0);
  EXPECT_EQ(m.read32(reg::CAMERA_LEFT_STAMP_0_LO) - m.read32(reg::CAMERA_LEFT_STAMP_1_LO), 6 * 2000000u);
  renderTestPattern(0, 7, 32, 16, &pattern);
  EXPECT_EQ(m.sram[1000 + 17], pattern.at<uint8_t>(1, 2) | pattern.at<uint8_t>(1, 3) << 8);
}

TEST(FpgaCameraDevice, TheCoreWritesNoResultsIntoTheFrameBuffers) {
  std::unique_ptr<DeviceLink> link;
  ASSERT_TRUE(openDeviceLink("model", &link).ok());
  DeviceMemory m = link->memory();
  EXPECT_EQ(coreSramWords(m), kSramWords);
  m.write(reg::CAMERA_WIDTH, 640);
  m.write(reg::CAMERA_HEIGHT, 480);
  m.write(reg::CAMERA_BUFFERS, 1);
  m.write32(reg::CAMERA_BASE_LO, kSramWords - 309120);
  EXPECT_EQ(coreSramWords(m), kSramWords - 309120);
  const std::vector<Band> bands = planBands(640, 480, 9, true, 6, coreSramWords(m));
  ASSERT_FALSE(bands.empty());
  EXPECT_EQ(bands.size(), 11u) << "640x480 defaults beside a 640x480 frame buffer pair";
  for (const Band& b : bands) {
    EXPECT_LE(2ull * b.input_rows * 320 + uint64_t(b.output_rows) * 640 * 6, kSramWords - 309120);
  }
  // A band whose results would land in the frame buffers is refused.
  BandRegisters b;
  b.width = 32;
  b.height = 20;
  b.stride = 16;
  b.window = 5;
  b.range = 8;
  b.prefilter_cap = 31;
  b.output_first_row = 2;
  b.output_rows = 16;
  b.left_base = 0;
  b.right_base = 1000;
  b.result_base = kSramWords - 309120 - 100;
  b.write(&m);
  m.write(reg::CONTROL, bits::CONTROL_START | bits::CONTROL_IRQ_ENABLE);
  link->notifyControlWrite();
  ASSERT_EQ(link->waitInterrupt(0.01), WaitResult::kInterrupt);
  EXPECT_EQ((m.read(reg::STATUS) & bits::STATUS_ERROR_CODE) >> bits::STATUS_ERROR_CODE_SHIFT, error::BAD_MEMORY);
  // Its input bands may lie there (a held pair matched where the cameras wrote it).
  b.left_base = kSramWords - 309120;
  b.right_base = kSramWords - 309120 + 154560;
  b.result_base = 0;
  b.write(&m);
  m.write(reg::CONTROL, bits::CONTROL_START | bits::CONTROL_IRQ_ENABLE | bits::CONTROL_IRQ_ACK);
  link->notifyControlWrite();
  ASSERT_EQ(link->waitInterrupt(0.01), WaitResult::kInterrupt);
  EXPECT_TRUE(m.read(reg::STATUS) & bits::STATUS_DONE) << "input in the frame buffers runs";
  b.left_base = 0;
  b.right_base = 1000;
  b.result_base = kSramWords - 309120 - 100;
  b.write(&m);
  m.write(reg::CAMERA_BUFFERS, 0);  // given back: the same band runs
  m.write(reg::CONTROL, bits::CONTROL_START | bits::CONTROL_IRQ_ENABLE | bits::CONTROL_IRQ_ACK);
  link->notifyControlWrite();
  ASSERT_EQ(link->waitInterrupt(0.01), WaitResult::kInterrupt);
  EXPECT_TRUE(m.read(reg::STATUS) & bits::STATUS_DONE);
}

TEST(FpgaCameraModel, ReadsTheTestPatternWithStampsAtTheRateAndTheSkewMeasured) {
  FpgaCamera camera;
  ASSERT_TRUE(camera.open("model:camera-rate:25,camera-skew-us:250", 0.5).ok());
  ASSERT_TRUE(camera.configure(64, 48).ok());
  ASSERT_TRUE(camera.start().ok());
  cv::Mat left, right, expected;
  std::vector<CameraPair> pairs;
  const uint8_t* previous = nullptr;
  for (int k = 0; k < 5; ++k) {
    CameraPair pair;
    const Status s = camera.readPair(1.0, &left, &right, &pair);
    ASSERT_TRUE(s.ok()) << s.message();
    EXPECT_EQ(pair.sequence, uint64_t(k));
    renderTestPattern(0, k, 64, 48, &expected);
    EXPECT_TRUE(equal(left, expected)) << "left of pair " << k;
    renderTestPattern(1, k, 64, 48, &expected);
    EXPECT_TRUE(equal(right, expected)) << "right of pair " << k;
    if (k > 0) {
      EXPECT_EQ(left.data, previous) << "the caller's buffer, not a new one";
    }
    previous = left.data;
    EXPECT_EQ(pair.skewNs(), 250000) << "250 us on the device clock";
    EXPECT_EQ(pair.right_stamp_ns - pair.left_stamp_ns, 250000);
    pairs.push_back(pair);
  }
  for (int k = 1; k < 5; ++k) {
    EXPECT_EQ(pairs[k].left_cycles - pairs[k - 1].left_cycles, 2000000) << "25 Hz at 50 MHz";
    EXPECT_EQ(pairs[k].left_stamp_ns - pairs[k - 1].left_stamp_ns, 40000000);
  }
  EXPECT_EQ(camera.counters().pairs, 5u);
  EXPECT_EQ(camera.counters().dropped_device, 0u);
}

TEST(FpgaCameraModel, ReadsImageFilesBitExact) {
  const CameraFiles files(3, cv::Size(37, 23));
  FpgaCamera camera;
  ASSERT_TRUE(camera.open("model:camera-left:" + files.leftGlob() + ",camera-right:" + files.rightGlob(), 0.5).ok());
  ASSERT_TRUE(camera.configure(37, 23).ok());
  ASSERT_TRUE(camera.start().ok());
  cv::Mat left, right;
  for (int k = 0; k < 5; ++k) {
    CameraPair pair;
    ASSERT_TRUE(camera.readPair(1.0, &left, &right, &pair).ok());
    EXPECT_TRUE(equal(left, files.left[k % 3])) << "pair " << k << ": the files loop";
    EXPECT_TRUE(equal(right, files.right[k % 3])) << "pair " << k;
  }
  // Configured for another size than the cameras deliver: the device says so.
  ASSERT_TRUE(camera.stop().ok());
  ASSERT_TRUE(camera.configure(36, 23).ok());
  ASSERT_TRUE(camera.start().ok());
  CameraPair pair;
  const Status s = camera.readPair(1.0, &left, &right, &pair);
  EXPECT_TRUE(contains(s, "FRAME_SIZE")) << s.message();
}

TEST(FpgaCameraModel, CamerasThatStopDeliveringAreAnErrorNotAHang) {
  FpgaCamera camera;
  ASSERT_TRUE(camera.open("model:camera-stop:3", 0.5).ok());
  ASSERT_TRUE(camera.configure(32, 16).ok());
  ASSERT_TRUE(camera.start().ok());
  cv::Mat left, right;
  CameraPair pair;
  for (int k = 0; k < 3; ++k) ASSERT_TRUE(camera.readPair(1.0, &left, &right, &pair).ok());
  Status s = camera.readPair(0.5, &left, &right, &pair);
  EXPECT_TRUE(contains(s, "no pair from the cameras of model within 0.5")) << s.message();
  s = camera.readPair(5.0, &left, &right, &pair);
  EXPECT_TRUE(contains(s, "SIGNAL_LOST (the cameras stopped delivering")) << s.message();
  EXPECT_FALSE(camera.start().ok() && camera.readPair(5.0, &left, &right, &pair).ok()) << "still silent";
}

TEST(FpgaCameraModel, MapsTheDeviceClockWithWrapping) {
  DeviceClock clock;
  clock.anchor(0xFFFFFF00u, 1000000000000, 1000000002000);
  EXPECT_EQ(clock.uncertaintyNs(), 1000);
  EXPECT_EQ(clock.wallNs(clock.extend(0xFFFFFF00u)), 1000000001000);
  EXPECT_EQ(clock.extend(0x00000100u), int64_t(0xFFFFFF00u) + 0x200) << "across the 32-bit wrap";
  EXPECT_EQ(clock.wallNs(clock.extend(0x00000100u)), 1000000001000 + 0x200 * 20);
  EXPECT_EQ(clock.extend(0xFFFFFF80u), int64_t(0xFFFFFF80u)) << "back before the wrap";
  EXPECT_EQ(DeviceClock::cyclesToNs(-3), -60);
}

TEST(FpgaCameraProcess, ReadsFilesBitExactOverSharedMemoryBesideTheMatcher) {
  const CameraFiles files(2, cv::Size(64, 40));
  testing_support::FpgaEmulatorProcess emulator("camera");
  ASSERT_TRUE(emulator.start({"--camera-left", files.leftGlob(), "--camera-right", files.rightGlob(),
                              "--camera-rate", "50", "--camera-skew-us", "300"}));
  FpgaCamera camera;
  Status s = camera.open(emulator.device(), 1.0);
  ASSERT_TRUE(s.ok()) << s.message();
  ASSERT_TRUE(camera.configure(64, 40).ok());
  ASSERT_TRUE(camera.start().ok());
  cv::Mat left, right;
  CameraPair first, pair;
  ASSERT_TRUE(camera.readPair(2.0, &left, &right, &first).ok());
  int index = fileIndex(files.left, files.right, left, right);
  EXPECT_GE(index, 0) << "a pair of the files, both views of one";
  EXPECT_EQ(first.skewNs(), 300000);
  // The matcher on the same device meanwhile: its bands stay below the frame buffers.
  FpgaDriver driver;
  ASSERT_TRUE(driver.open(emulator.device(), 2.0).ok());
  MatcherOptions options;
  options.window_size = 7;
  options.disparity_range = 16;
  MatchingEvidence evidence;
  std::string reason;
  FrameReport report;
  EXPECT_EQ(driver.match(files.left[0], files.right[0], options, 2.0, &evidence, &reason, &report), DeviceFault::kNone)
      << reason;
  CameraPair last = first;
  for (int k = 0; k < 3; ++k) {
    ASSERT_TRUE(camera.readPair(2.0, &left, &right, &pair).ok());
    // Stamps of the device's schedule: whole 20 ms camera frames apart, whatever the host's
    // pace; the files advance one a camera frame.
    const int64_t frames = (pair.left_cycles - last.left_cycles) / 1000000;
    EXPECT_EQ((pair.left_cycles - last.left_cycles) % 1000000, 0) << "whole 50 Hz periods";
    EXPECT_GE(frames, int64_t(pair.sequence - last.sequence));
    EXPECT_GT(pair.sequence, last.sequence);
    index = static_cast<int>((index + frames) % 2);
    EXPECT_EQ(fileIndex(files.left, files.right, left, right), index) << "pair " << pair.sequence;
    EXPECT_EQ(pair.skewNs(), 300000);
    last = pair;
  }
}

TEST(FpgaCameraProcess, NoCamerasStoppedCamerasAndAKilledEmulatorAreClearErrors) {
  testing_support::FpgaEmulatorProcess emulator("camera_faults");
  EXPECT_FALSE(emulator.start({"--camera-rate", "100"})) << "refused: the cameras run at 1..50 Hz";
  EXPECT_FALSE(emulator.start({"--camera-left", "/nonexistent/*.png", "--camera-right", "/nonexistent/*.png"}));
  ASSERT_TRUE(emulator.start({"--no-cameras"}));
  FpgaCamera camera;
  Status s = camera.open(emulator.device(), 1.0);
  EXPECT_TRUE(contains(s, "has no stereo camera interfaces")) << s.message();
  emulator.stop();

  ASSERT_TRUE(emulator.start({"--camera-rate", "50", "--inject", "camera-stop:2"}));
  ASSERT_TRUE(camera.open(emulator.device(), 1.0).ok());
  ASSERT_TRUE(camera.configure(32, 16).ok());
  ASSERT_TRUE(camera.start().ok());
  cv::Mat left, right;
  CameraPair pair;
  for (int k = 0; k < 2; ++k) ASSERT_TRUE(camera.readPair(2.0, &left, &right, &pair).ok());
  s = camera.readPair(3.0, &left, &right, &pair);  // the device's watchdog: 1.34 s
  EXPECT_TRUE(contains(s, "SIGNAL_LOST")) << s.message();
  emulator.stop();

  ASSERT_TRUE(emulator.start({"--camera-rate", "50"}));
  ASSERT_TRUE(camera.open(emulator.device(), 1.0).ok());
  ASSERT_TRUE(camera.configure(32, 16).ok());
  ASSERT_TRUE(camera.start().ok());
  ASSERT_TRUE(camera.readPair(2.0, &left, &right, &pair).ok());
  emulator.stop(SIGKILL);  // gone without a word
  s = Status::Ok();
  for (int k = 0; k < 3 && s.ok(); ++k) s = camera.readPair(2.0, &left, &right, &pair);
  EXPECT_FALSE(s.ok());
  EXPECT_TRUE(contains(s, "vanished") || contains(s, "nobody serves")) << s.message();
}

}  // namespace
}  // namespace fpga
}  // namespace embedded_stereo
