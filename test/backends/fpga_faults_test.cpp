// The FPGA backend when its device misbehaves: every injected fault (a hung core, a wrong
// checksum, a bit flipped in read-back, a wrong identity, a slow device, the device gone
// mid-frame) costs no frame: each frame comes out equal to the CPU backend's, from the device
// or from the fallback, and the status counts what happened. With fallback none a failed
// frame is an error, never output. Through the in-process model and through a real
// fpga_emulator process on shared memory (killed and restarted).
#include <gtest/gtest.h>

#include <chrono>
#include <csignal>
#include <cstdio>
#include <string>
#include <thread>
#include <vector>

#include <sys/wait.h>
#include <unistd.h>

#include "fpga_emulator_process.h"
#include "fpga_evidence_checks.h"
#include "../support/test_data.h"
#include "embedded_stereo/backends/cpu_backend.h"
#include "embedded_stereo/backends/fpga_backend.h"
#include "../../src/backends/fpga/device_link.h"

namespace embedded_stereo {
namespace {

MatcherOptions smallOptions() {
  MatcherOptions o;
  o.window_size = 7;
  o.disparity_range = 16;
  return o;
}

// Runs `frames` frames through an FPGA backend with `settings`; every frame must equal the
// CPU backend's. Returns the backends' names per frame.
std::vector<std::string> runFrames(FpgaBackend* fpga, int frames) {
  CpuBackend cpu;
  EXPECT_TRUE(cpu.configure(smallOptions()).ok());
  std::vector<std::string> produced_by;
  for (int i = 0; i < frames; ++i) {
    cv::Mat left, right;
    shiftedFrame(i, &left, &right);
    MatchingEvidence a, b;
    const Status s = fpga->compute(left, right, &a);
    EXPECT_TRUE(s.ok()) << "frame " << i << ": " << s.message();
    if (!s.ok()) {
      produced_by.push_back("error");
      continue;
    }
    EXPECT_TRUE(cpu.compute(left, right, &b).ok());
    EXPECT_EQ(cv::norm(a.disparity, b.disparity, cv::NORM_INF), 0) << "frame " << i << " from " << a.backend;
    EXPECT_EQ(cv::norm(a.second_cost, b.second_cost, cv::NORM_INF), 0) << "frame " << i;
    EXPECT_EQ(cv::norm(a.right_disparity, b.right_disparity, cv::NORM_INF), 0) << "frame " << i;
    produced_by.push_back(a.backend);
  }
  return produced_by;
}

bool fromFallback(const std::string& backend) { return backend.rfind("cpu (fallback: ", 0) == 0; }

std::unique_ptr<FpgaBackend> backend(const std::string& device, const std::string& fallback = "embedded_stereo/cpu",
                                     const std::string& timeout = "0.05") {
  std::unique_ptr<FpgaBackend> b(new FpgaBackend);
  EXPECT_TRUE(b->initialize({{"device", device}, {"fallback", fallback}, {"device_timeout", timeout}}).ok());
  EXPECT_TRUE(b->configure(smallOptions()).ok());
  return b;
}

TEST(FpgaFaults, AHungCoreIsResetAndItsFramesComeFromTheFallback) {
  auto fpga = backend("model:hang:3");
  const std::vector<std::string> by = runFrames(fpga.get(), 9);
  for (int i = 0; i < 9; ++i) {
    EXPECT_EQ(fromFallback(by[i]), (i + 1) % 3 == 0) << "frame " << i << ": " << by[i];
  }
  EXPECT_NE(by[2].find("timeout"), std::string::npos) << by[2];
  const BackendStatus s = fpga->status();
  EXPECT_EQ(statusValue(s, "faults: timeout"), "3");
  EXPECT_EQ(statusValue(s, "frames on the fallback"), "3");
  EXPECT_EQ(statusValue(s, "frames on the device"), "6");
  EXPECT_EQ(s.level, BackendStatus::kOk) << "back on the device after the reset: " << s.summary;
}

TEST(FpgaFaults, WrongChecksumsAndFlippedBitsAreCaughtAndRecomputed) {
  for (const char* device : {"model:checksum:2", "model:bitflip:2"}) {
    auto fpga = backend(device);
    const std::vector<std::string> by = runFrames(fpga.get(), 6);
    for (int i = 0; i < 6; ++i) EXPECT_EQ(fromFallback(by[i]), i % 2 == 1) << device << " frame " << i;
    EXPECT_NE(by[1].find("checksum mismatch"), std::string::npos) << by[1];
    EXPECT_EQ(statusValue(fpga->status(), "faults: checksum"), "3") << device;
  }
}

TEST(FpgaFaults, AWrongIdentityKeepsTheBackendOnTheFallback) {
  auto fpga = backend("model:identity");
  const std::vector<std::string> by = runFrames(fpga.get(), 3);
  for (const std::string& b : by) EXPECT_TRUE(fromFallback(b)) << b;
  EXPECT_NE(by[0].find("is not the stereo core"), std::string::npos) << by[0];
  const BackendStatus s = fpga->status();
  EXPECT_EQ(s.level, BackendStatus::kWarn);
  EXPECT_NE(s.summary.find("on the fallback"), std::string::npos) << s.summary;
}

TEST(FpgaFaults, ADeviceGoneMidFrameIsProbedAgainAndUsedWhenItReturns) {
  // The model vanishes in frame 2; the next probe (after the 0.5 s back-off) opens a new one.
  auto fpga = backend("model:exit:2");
  std::vector<std::string> by = runFrames(fpga.get(), 3);
  EXPECT_FALSE(fromFallback(by[0]));
  EXPECT_TRUE(fromFallback(by[1])) << by[1];
  EXPECT_NE(by[1].find("device gone"), std::string::npos) << by[1];
  EXPECT_TRUE(fromFallback(by[2])) << "still backing off: " << by[2];
  EXPECT_EQ(fpga->status().level, BackendStatus::kWarn);
  std::this_thread::sleep_for(std::chrono::milliseconds(600));
  by = runFrames(fpga.get(), 1);
  EXPECT_EQ(by[0], "fpga") << "resumed on the device";
  EXPECT_EQ(statusValue(fpga->status(), "faults: device gone"), "1");
  EXPECT_EQ(fpga->status().level, BackendStatus::kOk);
}

TEST(FpgaFaults, ASlowDeviceIsWaitedForUpToTheTimeout) {
  auto patient = backend("model:slow:20", "embedded_stereo/cpu", "1.0");
  for (const std::string& b : runFrames(patient.get(), 2)) EXPECT_EQ(b, "fpga");
  // In-process the model finishes before the driver waits: a slow board is a hang to it.
  auto hasty = backend("model:hang:1", "embedded_stereo/cpu", "0.02");
  for (const std::string& b : runFrames(hasty.get(), 2)) EXPECT_TRUE(fromFallback(b)) << b;
}

TEST(FpgaFaults, WithoutAFallbackAFailedFrameIsDroppedNeverPublishedWrong) {
  auto fpga = backend("model:checksum:2", "none");
  cv::Mat left, right;
  shiftedFrame(0, &left, &right);
  MatchingEvidence e;
  EXPECT_TRUE(fpga->compute(left, right, &e).ok());
  const Status s = fpga->compute(left, right, &e);
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.message().find("checksum mismatch"), std::string::npos) << s.message();
  EXPECT_NE(s.message().find("frame dropped (fallback none)"), std::string::npos) << s.message();
  EXPECT_EQ(statusValue(fpga->status(), "frames dropped"), "1");
}

TEST(FpgaFaults, FramesTheDeviceCannotTakeGoToTheFallbackWithoutAFault) {
  auto fpga = backend("model");
  cv::Mat wide = testing_support::randomImage(40, 700, CV_8UC1, 3);
  MatchingEvidence a, b;
  ASSERT_TRUE(fpga->compute(wide, wide, &a).ok());
  EXPECT_NE(a.backend.find("rows hold 640 pixels"), std::string::npos) << a.backend;
  CpuBackend cpu;
  ASSERT_TRUE(cpu.configure(smallOptions()).ok());
  ASSERT_TRUE(cpu.compute(wide, wide, &b).ok());
  EXPECT_EQ(cv::norm(a.disparity, b.disparity, cv::NORM_INF), 0);
  EXPECT_EQ(statusValue(fpga->status(), "faults: timeout"), "0");
  EXPECT_EQ(fpga->status().level, BackendStatus::kOk);
}

// A setting a backend does not take (a parameter file shared between backends) is left out and
// reported for a warning; a setting it takes with a bad value is refused with the reason.
TEST(FpgaFaults, SettingsAreCheckedByName) {
  FpgaBackend fpga;
  IgnoredSettings ignored;
  ASSERT_TRUE(fpga.initialize({{"devise", "model"}, {"device", "model"}}, &ignored).ok());
  ASSERT_EQ(ignored.names, std::vector<std::string>{"devise"});
  EXPECT_EQ(ignored.describe(fpga),
            "backend 'fpga' takes no setting 'devise' (it takes device, fallback, device_timeout, verify_pixels): ignored");
  EXPECT_NE(fpga.initialize({{"fallback", "gpu"}}).message().find("use embedded_stereo/cpu or none"),
            std::string::npos);
  EXPECT_NE(fpga.initialize({{"device_timeout", "-1"}}).message().find("device_timeout"), std::string::npos);
  EXPECT_FALSE(fpga.initialize({{"device", "tcp:board"}}).ok()) << "a bad device name is refused";
  CpuBackend cpu;
  ASSERT_TRUE(cpu.initialize({{"device", "shm:stereo"}, {"fallback", "none"}}, &ignored).ok());
  EXPECT_EQ(ignored.names, (std::vector<std::string>{"device", "fallback"}));
  EXPECT_EQ(ignored.describe(cpu), "backend 'cpu' takes no setting 'device', 'fallback' (it takes none): ignored");
  ASSERT_TRUE(cpu.initialize({}, &ignored).ok());
  EXPECT_TRUE(ignored.empty());
  EXPECT_EQ(ignored.describe(cpu), "");
  // The CPU backend still matches after the ignored settings.
  ASSERT_TRUE(cpu.configure(smallOptions()).ok());
  MatchingEvidence evidence;
  const cv::Mat image(40, 64, CV_8UC1, cv::Scalar(7));
  EXPECT_TRUE(cpu.compute(image, image, &evidence).ok());
  MatcherOptions o;
  o.window_size = 13;
  EXPECT_NE(fpga.configure(o).message().find("supports windows 3..11"), std::string::npos);
  o = MatcherOptions();
  o.prefilter = Prefilter::kGaussian;
  EXPECT_NE(fpga.configure(o).message().find("no prefilter 'gaussian'"), std::string::npos);
}

// Census costs and semi-global aggregation are the CPU backend's until the core learns them:
// the FPGA backend refuses them with the reason and keeps its configuration.
TEST(FpgaFaults, CensusAndSemiGlobalOptionsAreRefusedWithTheReason) {
  FpgaBackend fpga;
  ASSERT_TRUE(fpga.initialize({{"device", "model"}}).ok());
  ASSERT_TRUE(fpga.configure(smallOptions()).ok());
  MatcherOptions o = smallOptions();
  o.cost = MatchingCost::kCensus;
  Status s = fpga.configure(o);
  EXPECT_NE(s.message().find("no matching cost 'census'"), std::string::npos) << s.message();
  EXPECT_NE(s.message().find("the FPGA core computes SAD over the window only"), std::string::npos) << s.message();
  o = smallOptions();
  o.aggregation = Aggregation::kSgm4;
  s = fpga.configure(o);
  EXPECT_NE(s.message().find("no aggregation 'sgm4'"), std::string::npos) << s.message();
  EXPECT_EQ(fpga.options().aggregation, Aggregation::kWindow);
  CpuBackend cpu;
  EXPECT_TRUE(cpu.configure(o).ok());
}

// The real thing: the fpga_emulator process serving shm:NAME, the driver's mmap link.
class FpgaEmulatorProcess : public ::testing::Test {
 protected:
  void start(const std::vector<std::string>& inject = {}) {
    std::vector<std::string> args;
    for (const std::string& f : inject) args.insert(args.end(), {"--inject", f});
    ASSERT_TRUE(emulator_.start(args)) << "fpga_emulator did not start";
  }
  void stop(int signal = SIGTERM) { emulator_.stop(signal); }
  std::string device() const { return emulator_.device(); }

  testing_support::FpgaEmulatorProcess emulator_{"test"};
};

TEST_F(FpgaEmulatorProcess, ServesTheDriverBitExactOverSharedMemory) {
  start();
  auto fpga = backend(device(), "embedded_stereo/cpu", "2.0");
  for (const std::string& b : runFrames(fpga.get(), 4)) EXPECT_EQ(b, "fpga");
  EXPECT_NE(fpga->status().summary.find("on the device " + device()), std::string::npos);
}

TEST_F(FpgaEmulatorProcess, InjectedFaultsInTheProcessCostNoFrame) {
  start({"hang:2", "bitflip:3"});
  auto fpga = backend(device(), "embedded_stereo/cpu", "0.3");
  const std::vector<std::string> by = runFrames(fpga.get(), 6);
  for (int i = 0; i < 6; ++i) {
    const bool faulty = (i + 1) % 2 == 0 || (i + 1) % 3 == 0;
    EXPECT_EQ(fromFallback(by[i]), faulty) << "frame " << i << ": " << by[i];
  }
  EXPECT_EQ(statusValue(fpga->status(), "faults: timeout"), "3");
  EXPECT_EQ(statusValue(fpga->status(), "faults: checksum"), "1") << "frame 3 (frame 6 hangs first)";
}

TEST_F(FpgaEmulatorProcess, AKilledEmulatorCostsNoFrameAndARestartedOneIsUsedAgain) {
  start();
  auto fpga = backend(device(), "embedded_stereo/cpu", "2.0");
  EXPECT_EQ(runFrames(fpga.get(), 1)[0], "fpga");
  stop(SIGKILL);  // gone without a word, its files left behind
  std::vector<std::string> by = runFrames(fpga.get(), 2);
  for (const std::string& b : by) EXPECT_TRUE(fromFallback(b)) << b;
  EXPECT_NE(by[0].find("device gone"), std::string::npos) << by[0];
  start();
  std::this_thread::sleep_for(std::chrono::milliseconds(1100));  // past the back-off
  by = runFrames(fpga.get(), 2);
  EXPECT_EQ(by[1], "fpga") << "resumed on the restarted emulator";
}

TEST_F(FpgaEmulatorProcess, AnEmulatorEndingMidFrameIsADeviceGone) {
  start({"exit:2"});
  auto fpga = backend(device(), "embedded_stereo/cpu", "2.0");
  const std::vector<std::string> by = runFrames(fpga.get(), 3);
  EXPECT_EQ(by[0], "fpga");
  EXPECT_TRUE(fromFallback(by[1])) << by[1];
  EXPECT_NE(by[1].find("device gone"), std::string::npos) << by[1];
  int status = 0;
  EXPECT_TRUE(emulator_.waitForExit(&status));
  EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 3);
}

}  // namespace
}  // namespace embedded_stereo
