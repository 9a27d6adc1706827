// rostest node: the synthetic scene (textured plane and box at known depths) played from a
// bag through launch/playback.launch. It waits until the pipeline is connected, resumes the
// paused player, records disparity, points2 and depth, and checks them against the ground
// truth, which it renders itself from the same named scenario as the bag writer.
//
// Private parameters: scenario, namespace, lead_good, bad_rounds, tail_good, rate_hz (the
// sequence, as given to make_synthetic_bag_node), window_size, min_disparity,
// disparity_range (as given to the pipeline), player_service (rosbag's pause_playback; empty
// if the player is not paused), bag (deleted at the end), required_nodes (names that must
// still be alive at the end), the thresholds min_density, min_within_one_pixel,
// min_received_fraction, min_rate_hz, expected_cost / expected_aggregation (what the
// disparity nodelet's dynamic_reconfigure server must hold, e.g. sad / sgm4), and
// depth_image_proc_points (the cloud Debian's depth_image_proc point_cloud_xyz makes of
// depth/image_rect with its depth/camera_info; "" = not run).
#include <dynamic_reconfigure/Config.h>
#include <gtest/gtest.h>
#include <ros/ros.h>
#include <ros/topic.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <memory>
#include <string>
#include <utility>

#include "../support/synthetic_scene.h"
#include "../support/synthetic_sequence.h"
#include "pipeline_output_recorder.h"
#include "synthetic_output_checks.h"

namespace embedded_stereo {
namespace testing_support {
namespace {

const char* const kLeftFrame = "synthetic_left_optical";

struct TestSetup {
  std::string scenario, ns, player_service, bag;
  std::vector<std::string> required_nodes;
  std::string expected_cost, expected_aggregation, depth_image_proc_points;
  int window_size = 9, min_disparity = 0, disparity_range = 64;
  double min_density = 0.85, min_within_one = 0.9, min_received = 0.9, min_rate_hz = 4.0;
  SyntheticRig rig;
  SyntheticSceneGeometry geometry;
  SyntheticSequence sequence;
  SyntheticStereoPair truth;
  cv::Mat mask;
  bool pipeline_connected = false;
  bool player_resumed = false;
  double playback_wall_s = 0;
};

class PipelineSyntheticTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    setup_ = new TestSetup;
    TestSetup& s = *setup_;
    ros::NodeHandle nh, pnh("~");
    pnh.param<std::string>("scenario", s.scenario, "parallel");
    pnh.param<std::string>("namespace", s.ns, "/stereo");
    pnh.param<std::string>("player_service", s.player_service, "");
    pnh.param<std::string>("bag", s.bag, "");
    pnh.param("required_nodes", s.required_nodes, std::vector<std::string>());
    pnh.param<std::string>("expected_cost", s.expected_cost, "");
    pnh.param<std::string>("expected_aggregation", s.expected_aggregation, "");
    pnh.param<std::string>("depth_image_proc_points", s.depth_image_proc_points, "");
    int lead = 8, rounds = 2, tail = 12;
    double rate = 10.0;
    pnh.param("lead_good", lead, lead);
    pnh.param("bad_rounds", rounds, rounds);
    pnh.param("tail_good", tail, tail);
    pnh.param("rate_hz", rate, rate);
    pnh.param("window_size", s.window_size, s.window_size);
    pnh.param("min_disparity", s.min_disparity, s.min_disparity);
    pnh.param("disparity_range", s.disparity_range, s.disparity_range);
    pnh.param("min_density", s.min_density, s.min_density);
    pnh.param("min_within_one_pixel", s.min_within_one, s.min_within_one);
    pnh.param("min_received_fraction", s.min_received, s.min_received);
    pnh.param("min_rate_hz", s.min_rate_hz, s.min_rate_hz);
    if (!syntheticScenario(s.scenario, &s.rig, &s.geometry)) return;
    s.sequence = makeSyntheticSequence(lead, rounds, tail, rate);
    s.truth = renderSyntheticScene(s.rig, s.geometry);
    s.mask = evaluationMask(s.truth, s.window_size, s.min_disparity,
                            s.min_disparity + s.disparity_range - 1);

    recorder_ = new PipelineOutputRecorder(nh, s.ns, s.sequence, s.depth_image_proc_points);
    ros::AsyncSpinner spinner(2);
    spinner.start();
    const ros::WallTime connect_deadline = ros::WallTime::now() + ros::WallDuration(60.0);
    while (ros::ok() && !recorder_->pipelineConnected() && ros::WallTime::now() < connect_deadline)
      ros::WallDuration(0.1).sleep();
    s.pipeline_connected = recorder_->pipelineConnected();
    ros::WallDuration(1.0).sleep();  // let the remaining connections of the chain settle
    const ros::WallTime start = ros::WallTime::now();
    s.player_resumed =
        s.player_service.empty() || PipelineOutputRecorder::resumePlayer(s.player_service, 20.0);
    const double duration = s.sequence.frames.size() / rate;
    const ros::WallTime deadline = ros::WallTime::now() + ros::WallDuration(duration + 20.0);
    while (ros::ok() && !recorder_->complete() && ros::WallTime::now() < deadline)
      ros::WallDuration(0.1).sleep();
    ros::WallDuration(0.5).sleep();  // late frames
    recorder_->shutdown();
    spinner.stop();
    s.playback_wall_s = (ros::WallTime::now() - start).toSec();
    if (!s.bag.empty()) std::remove(s.bag.c_str());
  }

  static void TearDownTestSuite() {
    delete recorder_;
    delete setup_;
  }

  void SetUp() override {
    ASSERT_FALSE(setup_->sequence.frames.empty())
        << "unknown ~scenario '" << setup_->scenario << "'";
    ASSERT_TRUE(setup_->pipeline_connected)
        << "within 60 s, " << setup_->ns << "/{disparity,points2,depth} got no publisher or "
        << setup_->ns << "/{left,right}/image_raw no subscriber";
    ASSERT_TRUE(setup_->player_resumed)
        << "the rosbag player's service " << setup_->player_service << " never appeared";
  }

  // Good frames received on a topic, and those after the last bad frame.
  template <class Record>
  static int goodReceived(const Record& r, int after = -1) {
    int n = 0;
    for (const auto& kv : r.by_frame)
      n += kv.first > after && setup_->sequence.frames[kv.first] == SyntheticFrameKind::kGood;
    return n;
  }

  static TestSetup* setup_;
  static PipelineOutputRecorder* recorder_;
};

TestSetup* PipelineSyntheticTest::setup_ = nullptr;
PipelineOutputRecorder* PipelineSyntheticTest::recorder_ = nullptr;

TEST_F(PipelineSyntheticTest, DisparityMatchesTheGroundTruth) {
  const TestSetup& s = *setup_;
  ASSERT_FALSE(recorder_->disparity.by_frame.empty()) << "no disparity received at all";
  for (const auto& kv : recorder_->disparity.by_frame) {
    if (s.sequence.frames[kv.first] != SyntheticFrameKind::kGood) continue;
    const DisparityFigures f = checkDisparity(*kv.second, s.truth, s.mask, s.rig, kLeftFrame);
    SCOPED_TRACE("frame " + std::to_string(kv.first));
    EXPECT_EQ(f.problem, "");
    ASSERT_GT(f.evaluated, s.truth.depth.total() / 2) << "evaluation mask too small";
    EXPECT_GE(f.density(), s.min_density)
        << f.valid << " of " << f.evaluated << " evaluated pixels";
    EXPECT_GE(f.withinOne(), s.min_within_one) << "mean |d - d_true| " << f.mean_abs_error << " px";
    if (kv.first == recorder_->disparity.by_frame.begin()->first)
      std::printf(
          "[%s] disparity: density %.4f of %d evaluated pixels, within 1 px %.4f, "
          "mean |error| %.4f px\n",
          s.scenario.c_str(), f.density(), f.evaluated, f.withinOne(), f.mean_abs_error);
    if (HasFailure()) break;
  }
}

TEST_F(PipelineSyntheticTest, PointCloudZIsWithinOnePercentOfTheTrueDepth) {
  const TestSetup& s = *setup_;
  int checked = 0;
  for (const auto& kv : recorder_->points.by_frame) {
    const auto disparity = recorder_->disparity.by_frame.find(kv.first);
    if (disparity == recorder_->disparity.by_frame.end()) continue;
    SCOPED_TRACE("frame " + std::to_string(kv.first));
    const CloudFigures f =
        checkCloud(*kv.second, *disparity->second, s.truth, s.mask, s.rig, kLeftFrame);
    ++checked;
    EXPECT_EQ(f.problem, "");
    EXPECT_GT(f.evaluated, s.min_density * cv::countNonZero(s.mask) * 0.95);
    EXPECT_LT(f.median_rel_z_error, 0.01);
    EXPECT_GE(f.within_one_percent, 0.9 * f.evaluated) << "of " << f.evaluated;
    EXPECT_EQ(f.validity_mismatch, 0) << "points must be finite exactly where d > 0";
    EXPECT_EQ(f.bad_xy, 0) << "x/z, y/z off the left pixel's ray (cx_left, cy, fx)";
    EXPECT_LE(f.bad_colour, f.finite / 100) << "rgb differs from the left image";
    if (checked == 1)
      std::printf("[%s] points2: median |z - Z| / Z %.5f, within 1%% %.4f of %d points\n",
                  s.scenario.c_str(), f.median_rel_z_error,
                  f.evaluated ? double(f.within_one_percent) / f.evaluated : 0.0, f.evaluated);
    if (HasFailure()) break;
  }
  EXPECT_GT(checked, 0) << "no points2 with a matching disparity frame";
}

TEST_F(PipelineSyntheticTest, DepthIsFocalLengthTimesBaselineOverDisparity) {
  const TestSetup& s = *setup_;
  int checked = 0;
  for (const auto& kv : recorder_->depth.by_frame) {
    const auto disparity = recorder_->disparity.by_frame.find(kv.first);
    if (disparity == recorder_->disparity.by_frame.end()) continue;
    SCOPED_TRACE("frame " + std::to_string(kv.first));
    const DepthFigures f = checkDepth(*kv.second, *disparity->second, s.truth, s.mask, kLeftFrame);
    ++checked;
    EXPECT_EQ(f.problem, "");
    EXPECT_GT(f.compared, 0);
    EXPECT_EQ(f.mismatched, 0) << "of " << f.compared << " depths differ from f T / d by > 1e-4";
    EXPECT_EQ(f.not_nan_where_invalid, 0) << "depth must be NaN where the disparity is invalid";
    EXPECT_LT(f.median_rel_error_vs_truth, 0.01);
    if (checked == 1)
      std::printf("[%s] depth: %d pixels equal to f T / d, median |Z - Z_true| / Z_true %.5f\n",
                  s.scenario.c_str(), f.compared, f.median_rel_error_vs_truth);
    if (HasFailure()) break;
  }
  EXPECT_GT(checked, 0) << "no depth with a matching disparity frame";
}

// depth/camera_info comes with every depth image: same stamp and frame, the depth's size, the
// rectified left camera (no distortion, R = I, K = P's 3x3 and P = the disparity's left P).
TEST_F(PipelineSyntheticTest, DepthHasItsCameraInfoBesideIt) {
  int checked = 0;
  for (const auto& kv : recorder_->depth.by_frame) {
    SCOPED_TRACE("frame " + std::to_string(kv.first));
    const auto info = recorder_->depth_info.by_frame.find(kv.first);
    ASSERT_NE(info, recorder_->depth_info.by_frame.end()) << "no depth/camera_info with the depth's stamp";
    const sensor_msgs::CameraInfo& i = *info->second;
    const sensor_msgs::Image& depth = *kv.second;
    EXPECT_EQ(i.header.frame_id, depth.header.frame_id);
    EXPECT_EQ(i.width, depth.width);
    EXPECT_EQ(i.height, depth.height);
    EXPECT_EQ(i.D, std::vector<double>(5, 0.0));
    for (int k = 0; k < 9; ++k) EXPECT_EQ(i.R[k], k % 4 == 0 ? 1.0 : 0.0) << "R[" << k << "]";
    for (int row = 0; row < 3; ++row) {
      for (int col = 0; col < 3; ++col) EXPECT_EQ(i.K[3 * row + col], i.P[4 * row + col]);
    }
    const auto disparity = recorder_->disparity.by_frame.find(kv.first);
    if (disparity != recorder_->disparity.by_frame.end()) {
      EXPECT_FLOAT_EQ(i.P[0], disparity->second->f) << "P[0] is the focal length of the disparity";
    }
    ++checked;
    if (HasFailure()) break;
  }
  EXPECT_GT(checked, 0) << "no depth received";
  EXPECT_EQ(recorder_->depth_info.unknown_stamps, 0);
}

// The byte offset of a float32 field of a cloud, -1 if it has none.
int fieldOffset(const sensor_msgs::PointCloud2& cloud, const std::string& name) {
  for (const auto& field : cloud.fields) {
    if (field.name == name && field.datatype == sensor_msgs::PointField::FLOAT32) return int(field.offset);
  }
  return -1;
}

// Debian's depth_image_proc point_cloud_xyz, the standard consumer of REP 118 depth, run on
// depth/image_rect with no remap of its camera_info: its cloud equals points2 point by point.
TEST_F(PipelineSyntheticTest, DepthImageProcCloudEqualsPoints2) {
  const TestSetup& s = *setup_;
  if (s.depth_image_proc_points.empty()) GTEST_SKIP() << "~depth_image_proc_points not set: not run";
  int clouds = 0;
  long compared = 0;
  double max_error = 0.0;
  for (const auto& kv : recorder_->depth_points.by_frame) {
    const auto points = recorder_->points.by_frame.find(kv.first);
    if (points == recorder_->points.by_frame.end()) continue;
    SCOPED_TRACE("frame " + std::to_string(kv.first));
    const sensor_msgs::PointCloud2& theirs = *kv.second;
    const sensor_msgs::PointCloud2& ours = *points->second;
    ASSERT_EQ(theirs.width, ours.width);
    ASSERT_EQ(theirs.height, ours.height);
    const long n = long(ours.width) * ours.height;
    const int their_x = fieldOffset(theirs, "x"), our_x = fieldOffset(ours, "x");
    ASSERT_GE(their_x, 0);
    ASSERT_GE(our_x, 0);
    ASSERT_EQ(fieldOffset(theirs, "z") - their_x, 8) << "x, y, z as consecutive floats";
    ASSERT_EQ(fieldOffset(ours, "z") - our_x, 8);
    long mismatched_validity = 0;
    for (long p = 0; p < n; ++p) {
      float a[3], b[3];
      std::memcpy(a, &theirs.data[size_t(p) * theirs.point_step + their_x], sizeof(a));
      std::memcpy(b, &ours.data[size_t(p) * ours.point_step + our_x], sizeof(b));
      const bool valid_a = std::isfinite(a[2]), valid_b = std::isfinite(b[2]);
      if (valid_a != valid_b) {
        ++mismatched_validity;
        continue;
      }
      if (!valid_a) continue;
      for (int c = 0; c < 3; ++c) max_error = std::max(max_error, double(std::fabs(a[c] - b[c])));
      ++compared;
    }
    EXPECT_EQ(mismatched_validity, 0) << "points valid in one cloud only";
    ++clouds;
  }
  ASSERT_GT(clouds, 0) << "no depth_image_proc cloud with a points2 of the same frame on "
                       << s.depth_image_proc_points;
  EXPECT_GT(compared, 1000);
  EXPECT_LT(max_error, 1e-5) << "metres, largest |x, y, z difference|";
  std::printf("[%s] depth_image_proc point_cloud_xyz: %d clouds, %ld points, largest difference %.2e m\n",
              s.scenario.c_str(), clouds, compared, max_error);
}

TEST_F(PipelineSyntheticTest, OutputKeepsUpWithTheInputRate) {
  const TestSetup& s = *setup_;
  const int good = s.sequence.goodFrames();
  auto check = [&](const char* topic, int received, const std::vector<double>& arrivals) {
    EXPECT_GE(received, s.min_received * good) << topic << ": " << received << " of " << good;
    ASSERT_GE(arrivals.size(), 2u) << topic;
    const double span = arrivals.back() - arrivals.front();
    const double hz = span > 0 ? (arrivals.size() - 1) / span : 0.0;
    EXPECT_GE(hz, s.min_rate_hz) << topic;
    std::printf("[%s] %s: %d of %d good frames, %.2f Hz (input %.1f Hz, %zu frames, %.1f s)\n",
                s.scenario.c_str(), topic, received, good, hz, s.sequence.rate_hz,
                s.sequence.frames.size(), s.playback_wall_s);
  };
  check("disparity", goodReceived(recorder_->disparity), recorder_->disparity.arrival_wall_s);
  check("points2", goodReceived(recorder_->points), recorder_->points.arrival_wall_s);
  check("depth", goodReceived(recorder_->depth), recorder_->depth.arrival_wall_s);
}

// The launch file's matcher arguments reached the disparity nodelet: its dynamic_reconfigure
// server (which configures the backend from the same values) holds them.
TEST_F(PipelineSyntheticTest, TheDisparityNodeletHoldsTheLaunchArguments) {
  const TestSetup& s = *setup_;
  ASSERT_FALSE(s.expected_cost.empty() || s.expected_aggregation.empty())
      << "~expected_cost / ~expected_aggregation not set (synthetic_playback.xml sets them)";
  const auto config = ros::topic::waitForMessage<dynamic_reconfigure::Config>(
      s.ns + "/disparity/parameter_updates", ros::Duration(10.0));
  ASSERT_TRUE(config) << s.ns << "/disparity/parameter_updates: nothing within 10 s";
  const std::pair<const char*, const std::string*> expected[] = {
      {"cost", &s.expected_cost}, {"aggregation", &s.expected_aggregation}};
  for (const auto& e : expected) {
    std::string held = "(absent)";
    for (const auto& p : config->strs) {
      if (p.name == e.first) held = p.value;
    }
    EXPECT_EQ(held, *e.second) << e.first;
  }
}

TEST_F(PipelineSyntheticTest, BadFramesAreSkippedAndThePipelineSurvivesThem) {
  const TestSetup& s = *setup_;
  auto check = [&](const char* topic, const auto& record) {
    for (const auto& kv : record.by_frame)
      EXPECT_EQ(s.sequence.frames[kv.first], SyntheticFrameKind::kGood)
          << topic << " published for bad frame " << kv.first << " ("
          << toString(s.sequence.frames[kv.first]) << ")";
    EXPECT_EQ(record.unknown_stamps, 0) << topic << ": messages with stamps of no input frame";
    EXPECT_EQ(record.duplicates, 0) << topic << ": several messages for one frame";
    const int tail = static_cast<int>(s.sequence.frames.size()) - 1 - s.sequence.lastBadFrame();
    EXPECT_GE(goodReceived(record, s.sequence.lastBadFrame()), 0.8 * tail)
        << topic << ": output must go on after the bad frames";
  };
  check("disparity", recorder_->disparity);
  check("points2", recorder_->points);
  check("depth", recorder_->depth);
  for (const std::string& node : s.required_nodes)
    EXPECT_TRUE(PipelineOutputRecorder::nodeAnswers(node)) << node << " does not answer: died?";
}

}  // namespace
}  // namespace testing_support
}  // namespace embedded_stereo

int main(int argc, char** argv) {
  ::testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "pipeline_synthetic_test");
  ros::NodeHandle nh;  // keeps the node up for the whole test run
  return RUN_ALL_TESTS();
}
