// rostest node: the faults of issue 7 against a running pipeline (launch/pipeline.launch),
// with the frames published by this node. Every case sends a good frame, the fault, and a
// good frame, then checks that
//  - the manager and every nodelet are alive (they answer, and the manager still lists all
//    four nodelets: a broken bond unloads them from a manager that looks healthy);
//  - the refused frame produced no disparity, points2 or depth, and its reason reached
//    /rosout;
//  - the next good frame is published correctly: its disparity equals, bit for bit, what the
//    core (CpuBackend + ConfidenceFilter with the pipeline's options) computes from the
//    rectified images the pipeline published, its depth is f T / d, its cloud lies on the
//    pixels' rays, and all three match the synthetic scene's ground truth.
//
// Private parameters: namespace, manager, config (the YAML the pipeline loaded),
// approximate_sync and rectify_mode (as given to the pipeline: they decide what a fault must
// give), output_timeout (seconds per frame). A .test file picks cases with --gtest_filter.
#include <gtest/gtest.h>
#include <ros/ros.h>

#include <cmath>
#include <cstdlib>
#include <cstring>
#include <memory>

#include "../support/synthetic_scene.h"
#include "embedded_stereo/tools/stereo_options.h"
#include "hardening_frames.h"
#include "hardening_harness.h"
#include "pipeline_reference.h"
#include "synthetic_output_checks.h"

namespace embedded_stereo {
namespace testing_support {
namespace {

struct HardeningSetup {
  std::string ns = "/stereo", manager = "stereo_nodelet_manager", config, rectify_mode = "calibrated";
  bool approximate_sync = false;
  double output_timeout = 30.0;
  tools::StereoOptions options;
  SyntheticRig rig;
  SyntheticStereoPair truth;
  cv::Mat mask;
  StereoFrameMessages good;
  bool connected = false;
  double next_stamp = 1000.0;  // stamps go forward by 1 s a frame unless a case says otherwise
};

class Hardening : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    setup_ = new HardeningSetup;
    HardeningSetup& s = *setup_;
    ros::NodeHandle nh, pnh("~");
    pnh.param("namespace", s.ns, s.ns);
    pnh.param("manager", s.manager, s.manager);
    pnh.param("config", s.config, s.config);
    pnh.param("rectify_mode", s.rectify_mode, s.rectify_mode);
    pnh.param("approximate_sync", s.approximate_sync, false);
    pnh.param("output_timeout", s.output_timeout, s.output_timeout);
    config_status_ = new Status(tools::loadOptionsYamlFile(s.config, &s.options));
    SyntheticSceneGeometry geometry;
    syntheticScenario("parallel", &s.rig, &geometry);
    s.truth = renderSyntheticScene(s.rig, geometry);
    s.mask = evaluationMask(s.truth, s.options.matcher.window_size, s.options.matcher.min_disparity,
                            s.options.matcher.min_disparity + s.options.matcher.disparity_range - 1);
    s.good = goodFrame(s.rig, s.truth);
    harness_ = new HardeningHarness(nh, s.ns, s.manager);
    spinner_ = new ros::AsyncSpinner(2);
    spinner_->start();
    const ros::WallTime deadline = ros::WallTime::now() + ros::WallDuration(60.0);
    while (ros::ok() && !harness_->connected() && ros::WallTime::now() < deadline)
      ros::WallDuration(0.1).sleep();
    s.connected = harness_->connected();
    ros::WallDuration(1.0).sleep();  // the rest of the chain connects
  }

  static void TearDownTestSuite() {
    spinner_->stop();
    delete spinner_;
    delete harness_;
    delete config_status_;
    delete setup_;
  }

  void SetUp() override {
    ASSERT_TRUE(config_status_->ok()) << config_status_->message();
    ASSERT_TRUE(setup_->connected) << "within 60 s the pipeline did not connect to the raw topics";
    // A case after one that killed the manager fails at once instead of waiting for outputs.
    ASSERT_EQ(harness_->aliveProblems(), "") << "before the case";
  }

  static ros::Time nextStamp(double step = 1.0) {
    const ros::Time t(setup_->next_stamp);
    setup_->next_stamp += step;
    return t;
  }

  // Publishes `frame` at `stamp` and checks that it is published correctly.
  static void expectPublishedCorrectly(const StereoFrameMessages& frame, const ros::Time& stamp,
                                       Prefilter prefilter, const std::string& what) {
    harness_->publish(frame, stamp);
    expectCorrectOutput(frame, stamp, prefilter, what);
  }

  // Waits for the outputs of `frame`, published at `stamp`, and checks them (the file's
  // header says what correct means).
  static void expectCorrectOutput(const StereoFrameMessages& frame, const ros::Time& stamp,
                                  Prefilter prefilter, const std::string& what) {
    SCOPED_TRACE(what + " at " + std::to_string(stamp.toSec()));
    const ros::Time right_stamp = stamp + ros::Duration(frame.right_stamp_offset);
    ASSERT_TRUE(harness_->waitForOutputs(stamp, setup_->output_timeout, right_stamp))
        << "disparity, points2, depth and both rectified images did not all arrive within "
        << setup_->output_timeout << " s";
    const auto disparity = harness_->disparity(stamp);
    std::string problem;
    sensor_msgs::CameraInfo left_info = frame.left_info, right_info = frame.right_info;
    right_info.header.stamp = right_stamp;
    const auto left = harness_->leftRect(stamp), right = harness_->rightRect(right_stamp);
    ASSERT_TRUE(left && right) << "no rectified images recorded";
    tools::StereoOptions options = setup_->options;
    options.matcher.prefilter = prefilter;
    const stereo_msgs::DisparityImage expected =
        referenceDisparity(*left, *right, options, left_info, right_info, stamp, &problem);
    ASSERT_EQ(problem, "");
    EXPECT_EQ(compareDisparity(*disparity, expected), "") << "the disparity is not the core's";
    if (frame.left.width != static_cast<uint32_t>(setup_->rig.width)) return;  // not the scene
    const DisparityFigures d = checkDisparity(*disparity, setup_->truth, setup_->mask, setup_->rig,
                                              kHardeningLeftFrame);
    EXPECT_EQ(d.problem, "");
    EXPECT_GE(d.density(), 0.5);
    EXPECT_GE(d.withinOne(), 0.95) << "mean |error| " << d.mean_abs_error;
    const DepthFigures z = checkDepth(*harness_->depth(stamp), *disparity, setup_->truth, setup_->mask,
                                      kHardeningLeftFrame);
    EXPECT_EQ(z.problem, "");
    EXPECT_EQ(z.mismatched, 0);
    EXPECT_EQ(z.not_nan_where_invalid, 0);
    EXPECT_LT(z.median_rel_error_vs_truth, 0.01);
    const CloudFigures c = checkCloud(*harness_->points(stamp), *disparity, setup_->truth, setup_->mask,
                                      setup_->rig, kHardeningLeftFrame);
    EXPECT_EQ(c.problem, "");
    EXPECT_EQ(c.validity_mismatch, 0);
    EXPECT_EQ(c.bad_xy, 0);
    EXPECT_LT(c.median_rel_z_error, 0.01);
  }

  static void expectGood(const std::string& what, Prefilter prefilter = Prefilter::kSobelX) {
    expectPublishedCorrectly(setup_->good, nextStamp(), prefilter, what);
  }

  static void expectAlive(const std::string& after) {
    EXPECT_EQ(harness_->aliveProblems(), "") << "after " << after;
  }

  // Waits `settle_s`, then expects no output at any of `stamps`.
  static void expectNoOutput(const std::vector<ros::Time>& stamps, double settle_s, const std::string& what) {
    ros::WallDuration(settle_s).sleep();
    for (const ros::Time& t : stamps)
      EXPECT_EQ(harness_->outputsAt(t), 0) << what << ": output published for the refused frame at " << t;
  }

  static HardeningSetup* setup_;
  static Status* config_status_;
  static HardeningHarness* harness_;
  static ros::AsyncSpinner* spinner_;
};

HardeningSetup* Hardening::setup_ = nullptr;
Status* Hardening::config_status_ = nullptr;
HardeningHarness* Hardening::harness_ = nullptr;
ros::AsyncSpinner* Hardening::spinner_ = nullptr;

const uint8_t kWarn = rosgraph_msgs::Log::WARN, kError = rosgraph_msgs::Log::ERROR;

// Exact sync drops pairs whose stamps differ (right 5 ms late): counted and warned about.
// First of the cases: the unpaired warning is throttled to one per 5 s.
TEST_F(Hardening, skew_5ms) {
  expectGood("the first frame");
  const size_t log = harness_->logCount();
  StereoFrameMessages skewed = setup_->good;
  skewed.right_stamp_offset = 0.005;
  const ros::Time stamp = nextStamp();
  if (setup_->approximate_sync) {
    // ApproximateTime hands over a set of unequal stamps once every input's next message has
    // arrived (a later one could match better): the next frame releases it.
    harness_->publish(skewed, stamp);
    ros::WallDuration(0.5).sleep();  // the pipeline's subscribers queue one message
    const ros::Time next = nextStamp();
    harness_->publish(setup_->good, next);
    expectCorrectOutput(skewed, stamp, Prefilter::kSobelX, "approximate sync pairs 5 ms apart");
    expectCorrectOutput(setup_->good, next, Prefilter::kSobelX, "the frame after the skewed pair");
    return expectAlive("a skewed pair");
  }
  harness_->publish(skewed, stamp);
  expectNoOutput({stamp}, 1.5, "exact sync, right 5 ms late");
  expectGood("the frame after the skewed pair");
  const auto warnings = harness_->waitForLog(log, kWarn, "found no partner", 5.0, "disparity_nodelet.cpp");
  ASSERT_FALSE(warnings.empty()) << "the dropped pair was not warned about";
  EXPECT_NE(warnings[0].find("differ by 0.005"), std::string::npos) << warnings[0];
  EXPECT_NE(warnings[0].find("approximate_sync true"), std::string::npos) << warnings[0];
  EXPECT_GE(harness_->waitForDiagnostic("disparity", "unpaired left/image_rect", 1, 5.0), 1);
  EXPECT_GE(harness_->waitForDiagnostic("disparity", "unpaired right/image_rect", 1, 5.0), 1);
  expectAlive("a skewed pair");
}

// Fault 1: `dynparam set prefilter none` and back, a frame after each switch.
TEST_F(Hardening, prefilter_switch) {
  for (int round = 0; round < 3; ++round) {
    ASSERT_TRUE(harness_->setDisparityParameter("prefilter", "none"));
    expectGood("prefilter none, round " + std::to_string(round), Prefilter::kNone);
    ASSERT_TRUE(harness_->setDisparityParameter("prefilter", "xsobel"));
    expectGood("prefilter xsobel, round " + std::to_string(round), Prefilter::kSobelX);
  }
  expectAlive("switching the prefilter");
}

// Fault 2: one 8000x8000 pair, refused at once; 6 s later (bond heartbeat timeout: 4 s) every
// nodelet is still loaded.
TEST_F(Hardening, oversized_frame) {
  expectGood("the frame before");
  const size_t log = harness_->logCount();
  const ros::Time stamp = nextStamp();
  harness_->publish(noiseFrame(8000, 8000), stamp);
  EXPECT_FALSE(harness_->waitForLog(log, kError, "more than max_image_pixels 8388608", 10.0).empty())
      << "the refusal's reason did not reach /rosout";
  expectNoOutput({stamp}, 6.0, "8000x8000");
  expectAlive("an 8000x8000 frame");
  expectGood("the frame after");
}

// A frame at the limit (4096x2048 = 8 Mi pixels) goes through the whole pipeline, points2
// serialized for this process included, without breaking a bond.
TEST_F(Hardening, frame_at_the_limit) {
  SyntheticRig big = setup_->rig;
  big.width = 4096;
  big.height = 2048;
  const double scale = 4096.0 / setup_->rig.width;
  big.fx *= scale;
  big.cx_left = big.cx_right = (big.width - 1) / 2.0;
  big.cy = (big.height - 1) / 2.0;
  big.baseline /= scale;  // the same disparities as the small scene
  SyntheticSceneGeometry geometry;
  geometry.texel_pixels *= 2;
  const SyntheticStereoPair pair = renderSyntheticScene(big, geometry);
  const ros::Time stamp = nextStamp();
  harness_->publish(goodFrame(big, pair), stamp);
  ASSERT_TRUE(harness_->waitForOutputs(stamp, 4 * setup_->output_timeout)) << "4096x2048: no output";
  const cv::Mat mask = evaluationMask(pair, setup_->options.matcher.window_size, 0,
                                      setup_->options.matcher.disparity_range - 1);
  const DisparityFigures d = checkDisparity(*harness_->disparity(stamp), pair, mask, big, kHardeningLeftFrame);
  EXPECT_EQ(d.problem, "");
  EXPECT_GE(d.withinOne(), 0.95);
  EXPECT_EQ(harness_->points(stamp)->width, 4096u);
  harness_->forget(stamp);
  ros::WallDuration(5.0).sleep();
  expectAlive("a 4096x2048 frame");
  expectGood("the frame after");
}

// Fault 3: a full frame, six left-only sets 2000 s later, then full frames back at the old
// time: each of these must come out.
TEST_F(Hardening, time_jump_back) {
  expectGood("the frame before");
  const size_t log = harness_->logCount();
  StereoFrameMessages left_only = setup_->good;
  left_only.left_only = true;
  const double base = setup_->next_stamp;
  for (int i = 0; i < 6; ++i) {
    harness_->publish(left_only, ros::Time(base + 2000 + i));
    ros::WallDuration(0.1).sleep();
  }
  expectNoOutput({ros::Time(base + 2000), ros::Time(base + 2005)}, 1.0, "left-only sets");
  for (int i = 0; i < 3; ++i) expectGood("full frame " + std::to_string(i) + " after the jump back");
  const auto resets = harness_->waitForLog(log, kWarn, "input synchronisation reset", 5.0, "disparity_nodelet.cpp");
  ASSERT_EQ(resets.size(), 1u) << "the disparity nodelet warns once about the reset";
  // Whichever left input arrives first after the jump (camera_info comes straight from the
  // camera, the image through rectify) triggers it.
  EXPECT_NE(resets[0].find("stamps jumped back from " + std::to_string(int(base + 2005)) + ".000 to " +
                           std::to_string(int(base)) + ".000 s"),
            std::string::npos)
      << resets[0];
  EXPECT_EQ(harness_->logsSince(log, kWarn, "input synchronisation reset", "point_cloud_nodelet.cpp").size(), 1u);
  EXPECT_GE(harness_->waitForDiagnostic("disparity", "synchronisation resets", 1, 5.0), 1);
  EXPECT_GE(harness_->waitForDiagnostic("disparity", "unpaired left/image_rect", 6, 5.0), 6);
  expectAlive("a jump back in time");
}

// Fault 4: camera_infos with non-finite or implausible values. What a stage uses is refused
// with the value named; what no stage uses (K, D, R without rectification) passes.
TEST_F(Hardening, calibration_faults) {
  for (const CalibrationFault& fault : calibrationFaults()) {
    SCOPED_TRACE(fault.name);
    ros::WallDuration(2.2).sleep();  // the error logs are throttled to one per 2 s
    const size_t log = harness_->logCount();
    StereoFrameMessages frame = setup_->good;
    fault.apply(&frame.left_info, &frame.right_info);
    const ros::Time stamp = nextStamp();
    const bool refused = fault.used_without_rectification || setup_->rectify_mode == "calibrated";
    if (!refused) {
      expectPublishedCorrectly(frame, stamp, Prefilter::kSobelX, fault.name + " (not used)");
      continue;
    }
    harness_->publish(frame, stamp);
    const auto errors = harness_->waitForLog(log, kError, fault.expected, 10.0);
    EXPECT_FALSE(errors.empty()) << "no error naming '" << fault.expected << "'";
    for (const std::string& e : errors) {
      if (!fault.forbidden.empty()) {
        EXPECT_EQ(e.find(fault.forbidden), std::string::npos) << e;
      }
    }
    expectNoOutput({stamp}, 1.0, fault.name);
    expectAlive(fault.name);
    expectGood("the frame after " + fault.name);
  }
}

}  // namespace
}  // namespace testing_support
}  // namespace embedded_stereo

int main(int argc, char** argv) {
  ::testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "hardening_test");
  ros::NodeHandle nh;  // keeps the node up for the whole test run
  return RUN_ALL_TESTS();
}
