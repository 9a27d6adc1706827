// rostest node: the pipeline with backend embedded_stereo/fpga on device shm:NAME, served by
// the fpga_emulator process that pipeline.launch starts (emulator:=true), with faults
// injected into it (fpga_offload.test: a hung core every few device frames, the process
// ending mid-frame once, respawned). Publishes ~frames frames of the synthetic scene one at a
// time and checks that
//  - every input frame gives exactly one disparity, equal bit for bit to what the core's CPU
//    backend computes from the rectified images the pipeline published (as backend cpu
//    would publish it), and its depth and cloud;
//  - the frames the device failed came from the fallback (FrameStatistics.backend names it
//    and why), at least one for a timeout and one for the device gone, and the pipeline went
//    back to the device afterwards;
//  - the disparity nodelet's "backend" diagnostics count those faults and give the
//    modelled hardware frame rate.
// Private parameters: namespace, manager, config, frames, rate_hz, output_timeout,
// expect_timeouts, expect_gone (whether those faults are injected).
#include <gtest/gtest.h>
#include <ros/ros.h>

#include <map>
#include <mutex>
#include <string>

#include "../support/synthetic_scene.h"
#include "embedded_stereo/FrameStatistics.h"
#include "hardening_frames.h"
#include "hardening_harness.h"
#include "pipeline_reference.h"

namespace embedded_stereo {
namespace testing_support {
namespace {

TEST(FpgaOffload, EveryFrameComesOutOnceEqualToTheCpusWhateverTheDeviceDoes) {
  ros::NodeHandle nh, pnh("~");
  std::string ns = "/stereo", manager = "stereo_nodelet_manager", config;
  int frames = 40;
  double rate_hz = 4.0;
  double output_timeout = 30.0;
  bool expect_timeouts = true, expect_gone = true, expect_lies = false;
  pnh.param("namespace", ns, ns);
  pnh.param("manager", manager, manager);
  pnh.param("config", config, config);
  pnh.param("frames", frames, frames);
  pnh.param("rate_hz", rate_hz, rate_hz);
  pnh.param("output_timeout", output_timeout, output_timeout);
  pnh.param("expect_timeouts", expect_timeouts, expect_timeouts);
  pnh.param("expect_gone", expect_gone, expect_gone);
  pnh.param("expect_lies", expect_lies, expect_lies);
  tools::StereoOptions options;
  ASSERT_TRUE(tools::loadOptionsYamlFile(config, &options).ok()) << config;

  SyntheticRig rig;
  SyntheticSceneGeometry geometry;
  ASSERT_TRUE(syntheticScenario("parallel", &rig, &geometry));
  const StereoFrameMessages good = goodFrame(rig, renderSyntheticScene(rig, geometry));

  HardeningHarness harness(nh, ns, manager);
  std::mutex mutex;
  std::map<int64_t, std::string> backend_of;  // FrameStatistics.backend by stamp
  std::map<int64_t, int> statistics_count, disparity_count;
  ros::Subscriber statistics = nh.subscribe<FrameStatistics>(ns + "/statistics", 20, [&](const FrameStatistics::ConstPtr& m) {
    std::lock_guard<std::mutex> lock(mutex);
    backend_of[stampKey(m->header.stamp)] = m->backend;
    ++statistics_count[stampKey(m->header.stamp)];
  });
  ros::Subscriber disparity = nh.subscribe<stereo_msgs::DisparityImage>(ns + "/disparity", 20,
      [&](const stereo_msgs::DisparityImage::ConstPtr& m) {
        std::lock_guard<std::mutex> lock(mutex);
        ++disparity_count[stampKey(m->header.stamp)];
      });
  ros::AsyncSpinner spinner(2);
  spinner.start();
  const ros::WallTime deadline = ros::WallTime::now() + ros::WallDuration(60.0);
  while (ros::ok() && !(harness.connected() && statistics.getNumPublishers() > 0) && ros::WallTime::now() < deadline)
    ros::WallDuration(0.1).sleep();
  ASSERT_TRUE(harness.connected()) << "the pipeline did not connect within 60 s";
  // The emulator may come up after the nodelet: wait until the backend runs on the device.
  const ros::WallTime device_deadline = ros::WallTime::now() + ros::WallDuration(30.0);
  int warmup = 0;
  while (ros::ok() && harness.diagnosticSummary("disparity", "backend").rfind("on the device", 0) != 0 &&
         ros::WallTime::now() < device_deadline) {
    harness.publish(good, ros::Time(1000.0 + 0.5 * warmup++));
    ros::WallDuration(0.5).sleep();  // frames make the backend probe the device
  }
  ASSERT_EQ(harness.diagnosticSummary("disparity", "backend").rfind("on the device", 0), 0u)
      << "the backend never reached the device: " << harness.diagnosticSummary("disparity", "backend");

  int from_device = 0, from_fallback = 0, timeouts = 0, gone = 0, implausible = 0, input = 0;
  bool device_after_gone = false;
  ros::WallRate rate(rate_hz);  // a camera's pace: the respawned emulator comes back meanwhile
  for (int i = 0; i < frames; ++i) {
    const ros::Time stamp(2000.0 + i);
    SCOPED_TRACE("frame " + std::to_string(i));
    rate.sleep();
    harness.publish(good, stamp);
    ASSERT_TRUE(harness.waitForOutputs(stamp, output_timeout)) << "no output for the frame";
    const ros::WallTime settle = ros::WallTime::now() + ros::WallDuration(5.0);
    while (ros::ok() && ros::WallTime::now() < settle) {
      {
        std::lock_guard<std::mutex> lock(mutex);
        if (backend_of.count(stampKey(stamp))) break;
      }
      ros::WallDuration(0.02).sleep();
    }
    std::string backend;
    {
      std::lock_guard<std::mutex> lock(mutex);
      backend = backend_of[stampKey(stamp)];
    }
    std::string problem;
    const stereo_msgs::DisparityImage expected =
        referenceDisparity(*harness.leftRect(stamp), *harness.rightRect(stamp), options, good.left_info,
                           good.right_info, stamp, &problem);
    ASSERT_EQ(problem, "");
    EXPECT_EQ(compareDisparity(*harness.disparity(stamp), expected), "") << "from " << backend;
    if (backend == "fpga") {
      ++from_device;
      if (gone > 0) device_after_gone = true;
    } else {
      EXPECT_EQ(backend.rfind("cpu (fallback: ", 0), 0u) << backend;
      ++from_fallback;
      timeouts += backend.find("timeout") != std::string::npos;
      gone += backend.find("device gone") != std::string::npos;
      implausible += backend.find("implausible results") != std::string::npos;
      input += backend.find("input checksum mismatch") != std::string::npos;
    }
    std::printf("frame %2d: %s\n", i, backend.c_str());
  }
  ros::WallDuration(1.0).sleep();  // late duplicates would arrive by now
  {
    std::lock_guard<std::mutex> lock(mutex);
    for (int i = 0; i < frames; ++i) {
      const int64_t k = stampKey(ros::Time(2000.0 + i));
      EXPECT_EQ(disparity_count[k], 1) << "frame " << i << ": exactly one disparity";
      EXPECT_EQ(statistics_count[k], 1) << "frame " << i << ": exactly one statistics message";
    }
  }
  std::printf("fpga offload: %d of %d frames on the device, %d on the fallback (%d timeouts, %d device gone)\n",
              from_device, frames, from_fallback, timeouts, gone);
  EXPECT_GE(from_device, frames / 3) << "frames on the device";
  if (expect_timeouts) {
    EXPECT_GE(timeouts, 1) << "a hung core's frame from the fallback";
  }
  if (expect_gone) {
    EXPECT_GE(gone, 1) << "the frame of the emulator's exit from the fallback";
    EXPECT_TRUE(device_after_gone) << "back on the device once the respawned emulator answered";
  }
  if (expect_lies) {
    EXPECT_GE(implausible, 1) << "a frame of garbage results (or cycles) from the fallback";
    EXPECT_GE(input, 1) << "a frame matched from changed input from the fallback";
    EXPECT_GE(harness.waitForDiagnostic("disparity", "faults: implausible results", 1, 5.0, "backend"), 1);
    EXPECT_GE(harness.waitForDiagnostic("disparity", "faults: input checksum", 1, 5.0, "backend"), 1);
  }
  // Diagnostics say so.
  const double diagnosed_timeouts =
      harness.waitForDiagnostic("disparity", "faults: timeout", expect_timeouts ? 1 : 0, 5.0, "backend");
  const double diagnosed_gone =
      harness.waitForDiagnostic("disparity", "faults: device gone", expect_gone ? 1 : 0, 5.0, "backend");
  EXPECT_GE(diagnosed_timeouts, expect_timeouts ? 1 : 0);
  EXPECT_GE(diagnosed_gone, expect_gone ? 1 : 0);
  EXPECT_GE(harness.waitForDiagnostic("disparity", "frames on the fallback", from_fallback, 5.0, "backend"),
            from_fallback);
  EXPECT_GT(harness.waitForDiagnostic("disparity", "modelled hardware frame rate (Hz)", 1, 5.0, "backend"), 1.0);
  EXPECT_EQ(harness.diagnosticSummary("disparity", "backend").rfind("on the device", 0), 0u)
      << harness.diagnosticSummary("disparity", "backend");
  EXPECT_EQ(harness.aliveProblems(), "");
  spinner.stop();
}

}  // namespace
}  // namespace testing_support
}  // namespace embedded_stereo

int main(int argc, char** argv) {
  ::testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "fpga_offload_test");
  ros::NodeHandle nh;
  return RUN_ALL_TESTS();
}
