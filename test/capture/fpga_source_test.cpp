// The capture source "fpga" (makeFpgaStereoSource): pairs from the FPGA's camera interfaces
// through the in-process device model (its clock virtual: stamps exact) and a real
// fpga_emulator process: frames equal to what the cameras were fed, stamps at the rate, the
// constructed skew measured on the device clock, pairs beyond max_skew dropped and counted,
// pacing to `rate`, and devices without cameras, silent cameras and a killed emulator as
// clear errors.
#include <gtest/gtest.h>

#include <cstdlib>
#include <memory>
#include <string>
#include <vector>

#include <opencv2/imgcodecs.hpp>

#include "../backends/fpga_emulator_process.h"
#include "../support/test_data.h"
#include "../../src/backends/fpga/camera_feed.h"
#include "capture_test_files.h"
#include "embedded_stereo/capture/fpga_source.h"
#include "embedded_stereo/capture/stereo_source_factory.h"

namespace embedded_stereo {
namespace {

bool equal(const cv::Mat& a, const cv::Mat& b) {
  return a.size() == b.size() && a.type() == b.type() && cv::countNonZero(a != b) == 0;
}
bool contains(const Status& s, const std::string& text) { return s.message().find(text) != std::string::npos; }

StereoSourceOptions fpgaOptions(const std::string& device, int width = 64, int height = 48) {
  StereoSourceOptions o;
  o.source = "fpga";
  o.fpga_device = device;
  o.width = width;
  o.height = height;
  o.rate = 0;
  o.max_skew = 0.001;
  return o;
}

std::unique_ptr<StereoSource> opened(const StereoSourceOptions& options) {
  std::unique_ptr<StereoSource> source;
  Status s = makeStereoSource(options, &source);
  EXPECT_TRUE(s.ok()) << s.message();
  if (!source) return nullptr;
  s = source->open();
  EXPECT_TRUE(s.ok()) << s.message();
  return source;
}

TEST(FpgaSource, DeliversTheCamerasPairsWithDeviceStampsAndSkew) {
  auto source = opened(fpgaOptions("model:camera-rate:20,camera-skew-us:400"));
  ASSERT_TRUE(source);
  EXPECT_EQ(source->describe(), "fpga model:camera-rate:20,camera-skew-us:400");
  cv::Mat expected;
  StereoFrame frame, previous;
  for (int k = 0; k < 4; ++k) {
    const Status s = source->grab(1.0, &frame);
    ASSERT_TRUE(s.ok()) << s.message();
    EXPECT_EQ(frame.encoding, "mono8");
    EXPECT_EQ(frame.sequence, uint64_t(k));
    fpga::renderTestPattern(0, k, 64, 48, &expected);
    EXPECT_TRUE(equal(frame.left, expected)) << "pair " << k;
    fpga::renderTestPattern(1, k, 64, 48, &expected);
    EXPECT_TRUE(equal(frame.right, expected)) << "pair " << k;
    EXPECT_EQ(frame.right_stamp_ns - frame.left_stamp_ns, 400000) << "the constructed skew, 400 us";
    if (k > 0) {
      EXPECT_EQ(frame.left_stamp_ns - previous.left_stamp_ns, 50000000) << "20 Hz";
    }
    previous.left_stamp_ns = frame.left_stamp_ns;
  }
  const StereoSourceStatistics stats = source->statistics();
  EXPECT_EQ(stats.delivered, 4u);
  EXPECT_EQ(stats.dropped_skew, 0u);
  EXPECT_DOUBLE_EQ(stats.last_skew_ms, 0.4);
  EXPECT_DOUBLE_EQ(stats.max_abs_skew_ms, 0.4);
  source->close();
  ASSERT_TRUE(source->open().ok()) << "open again after close";
  ASSERT_TRUE(source->grab(1.0, &frame).ok());
  EXPECT_EQ(frame.sequence, 0u);
}

TEST(FpgaSource, DropsAndCountsPairsBeyondMaxSkew) {
  StereoSourceOptions o = fpgaOptions("model:camera-rate:20,camera-skew-us:-1500");
  o.max_skew = 0.001;  // 1 ms: every pair, 1.5 ms apart, is beyond it
  auto source = opened(o);
  ASSERT_TRUE(source);
  StereoFrame frame;
  const Status s = source->grab(0.5, &frame);
  EXPECT_FALSE(s.ok());
  EXPECT_TRUE(contains(s, "pairs dropped so far for a skew beyond max_skew")) << s.message();
  EXPECT_TRUE(contains(s, "(last -1.5")) << s.message();
  const StereoSourceStatistics stats = source->statistics();
  EXPECT_EQ(stats.delivered, 0u);
  EXPECT_EQ(stats.dropped_skew, 12u) << "the pairs of 0.5 s of device time at 20 Hz (11), and the one past it";
  o.max_skew = 0.002;  // within: delivered, measured
  source = opened(o);
  ASSERT_TRUE(source->grab(0.5, &frame).ok());
  EXPECT_DOUBLE_EQ(source->statistics().last_skew_ms, -1.5);
}

TEST(FpgaSource, KeepsPairsAtTheRateAskedFromFasterCameras) {
  StereoSourceOptions o = fpgaOptions("model:camera-rate:40");
  o.rate = 10;
  auto source = opened(o);
  ASSERT_TRUE(source);
  StereoFrame frame;
  ASSERT_TRUE(source->grab(1.0, &frame).ok());
  int64_t last = frame.left_stamp_ns;
  for (int k = 0; k < 3; ++k) {
    ASSERT_TRUE(source->grab(1.0, &frame).ok());
    EXPECT_EQ(frame.left_stamp_ns - last, 100000000) << "every fourth 40 Hz pair";
    last = frame.left_stamp_ns;
  }
}

TEST(FpgaSource, RefusesWhatTheInterfacesCannotDoAndReportsFaults) {
  std::unique_ptr<StereoSource> source;
  Status s = makeFpgaStereoSource(fpgaOptions("model", 700, 480), &source);
  EXPECT_TRUE(contains(s, "the FPGA's camera interfaces take 16..640 x 16..480")) << s.message();
  StereoSourceOptions o = fpgaOptions("model");
  o.max_skew = 0;
  EXPECT_TRUE(contains(makeFpgaStereoSource(o, &source), "max_skew")) ;
  EXPECT_TRUE(contains(makeFpgaStereoSource(fpgaOptions("usb:0"), &source), "use uio:/dev/uioN, shm:NAME, model or verilator"));

  ASSERT_TRUE(makeFpgaStereoSource(fpgaOptions("model:cameras:none"), &source).ok());
  s = source->open();
  EXPECT_TRUE(contains(s, "fpga model:cameras:none: model:cameras:none has no stereo camera interfaces")) << s.message();
  StereoFrame frame;
  EXPECT_TRUE(contains(source->grab(0.1, &frame), "not open"));

  ASSERT_TRUE(makeFpgaStereoSource(fpgaOptions("model", 640, 480), &source).ok());
  EXPECT_TRUE(source->open().ok()) << "640x480: single buffered, fits";

  auto silent = opened(fpgaOptions("model:camera-stop:2"));
  ASSERT_TRUE(silent);
  ASSERT_TRUE(silent->grab(1.0, &frame).ok());
  ASSERT_TRUE(silent->grab(1.0, &frame).ok());
  s = silent->grab(5.0, &frame);
  EXPECT_TRUE(contains(s, "SIGNAL_LOST (the cameras stopped delivering")) << s.message();
}

TEST(FpgaSource, ReadsImageFilesBitExactFromAnEmulatorAndReportsItsDeath) {
  capture_test::TempDir dir;
  std::vector<cv::Mat> lefts, rights;
  for (int k = 0; k < 2; ++k) {
    lefts.push_back(testing_support::randomImage(30, 40, CV_8UC1, 70 + k));
    rights.push_back(testing_support::randomImage(30, 40, CV_8UC1, 90 + k));
    cv::imwrite(dir.file("l" + std::to_string(k) + ".png"), lefts.back());
    cv::imwrite(dir.file("r" + std::to_string(k) + ".png"), rights.back());
  }
  testing_support::FpgaEmulatorProcess emulator("fpga_source");
  ASSERT_TRUE(emulator.start({"--camera-left", dir.file("l*.png"), "--camera-right", dir.file("r*.png"),
                              "--camera-rate", "50", "--camera-skew-us", "-120"}));
  auto source = opened(fpgaOptions(emulator.device(), 40, 30));
  ASSERT_TRUE(source);
  EXPECT_EQ(source->describe(), "fpga " + emulator.device());
  StereoFrame frame;
  for (int k = 0; k < 3; ++k) {
    const Status s = source->grab(2.0, &frame);
    ASSERT_TRUE(s.ok()) << s.message();
    const bool first = equal(frame.left, lefts[0]) && equal(frame.right, rights[0]);
    const bool second = equal(frame.left, lefts[1]) && equal(frame.right, rights[1]);
    EXPECT_TRUE(first || second) << "pair " << k << ": both views of one file pair";
    EXPECT_EQ(frame.right_stamp_ns - frame.left_stamp_ns, -120000);
  }
  emulator.stop(SIGKILL);
  Status s;
  for (int k = 0; k < 3 && s.ok(); ++k) s = source->grab(2.0, &frame);
  EXPECT_FALSE(s.ok());
  EXPECT_TRUE(contains(s, "fpga " + emulator.device() + ": ")) << s.message();
  EXPECT_TRUE(contains(s, "vanished") || contains(s, "nobody serves")) << s.message();
}

}  // namespace
}  // namespace embedded_stereo
