// rostest node: a soak of the whole pipeline (issue 7). Publishes ~frames small frames of the
// synthetic scene at ~rate_hz, records when each frame's disparity, depth and points2 arrive
// and samples the nodelet manager's resident memory, then checks that
//  - every frame produced its outputs (frames dropped while the host stalls are tolerated:
//    ~min_received, see soak.test)
//    and none is stuck: the last frame's arrive, and no output takes over ~max_latency_s;
//  - the manager's RSS stays flat after the warm-up: the median of the last tenth of the
//    samples within ~max_rss_growth (10 %) of the median of the first tenth after warm-up.
// It prints the figures (rates, latency percentiles, RSS) in any case.
#include <gtest/gtest.h>
#include <ros/ros.h>

#include <algorithm>
#include <cstdio>
#include <fstream>
#include <map>
#include <mutex>
#include <string>
#include <vector>

#include "../support/synthetic_scene.h"
#include "hardening_frames.h"
#include "hardening_harness.h"

namespace embedded_stereo {
namespace testing_support {
namespace {

// Resident memory of a process, MiB (VmRSS); -1 if unreadable.
double rssMiB(int pid) {
  std::ifstream status("/proc/" + std::to_string(pid) + "/status");
  std::string line;
  while (std::getline(status, line)) {
    if (line.rfind("VmRSS:", 0) == 0) return std::atof(line.c_str() + 6) / 1024.0;
  }
  return -1.0;
}

double percentile(std::vector<double> v, double p) {
  if (v.empty()) return NAN;
  std::sort(v.begin(), v.end());
  return v[std::min(v.size() - 1, static_cast<size_t>(p * (v.size() - 1) + 0.5))];
}

double median(std::vector<double> v) { return percentile(std::move(v), 0.5); }

TEST(Soak, ThousandsOfFramesKeepMemoryFlatAndNoFrameStuck) {
  ros::NodeHandle nh, pnh("~");
  std::string ns = "/stereo", manager = "stereo_nodelet_manager";
  int frames = 3000, warmup = 300;
  double rate_hz = 60.0, max_latency_s = 1.0, min_received = 0.90, max_rss_growth = 0.10;
  pnh.param("namespace", ns, ns);
  pnh.param("manager", manager, manager);
  pnh.param("frames", frames, frames);
  pnh.param("warmup_frames", warmup, warmup);
  pnh.param("rate_hz", rate_hz, rate_hz);
  pnh.param("max_latency_s", max_latency_s, max_latency_s);
  pnh.param("min_received", min_received, min_received);
  pnh.param("max_rss_growth", max_rss_growth, max_rss_growth);

  SyntheticRig rig;
  SyntheticSceneGeometry geometry;
  ASSERT_TRUE(syntheticScenario("parallel", &rig, &geometry));
  rig.width = 160;
  rig.height = 120;
  rig.fx /= 2;
  rig.cx_left = rig.cx_right = 79.5;
  rig.cy = 59.5;
  const StereoFrameMessages frame = goodFrame(rig, renderSyntheticScene(rig, geometry));

  HardeningHarness harness(nh, ns, manager, false);
  // Arrival (wall seconds) of each output by stamp; publication time by stamp.
  std::mutex mutex;
  std::map<int64_t, double> published, disparity_at, depth_at, points_at;
  auto record = [&](std::map<int64_t, double>* at) {
    return [&mutex, at](const ros::Time& stamp) {
      std::lock_guard<std::mutex> lock(mutex);
      at->emplace(stampKey(stamp), ros::WallTime::now().toSec());
    };
  };
  auto on_disparity = record(&disparity_at), on_depth = record(&depth_at), on_points = record(&points_at);
  ros::Subscriber subs[] = {
      nh.subscribe<stereo_msgs::DisparityImage>(ns + "/disparity", 100,
          [&](const stereo_msgs::DisparityImage::ConstPtr& m) { on_disparity(m->header.stamp); }),
      nh.subscribe<sensor_msgs::Image>(ns + "/depth/image_rect", 100,
          [&](const sensor_msgs::Image::ConstPtr& m) { on_depth(m->header.stamp); }),
      nh.subscribe<sensor_msgs::PointCloud2>(ns + "/points2", 100,
          [&](const sensor_msgs::PointCloud2::ConstPtr& m) { on_points(m->header.stamp); })};
  ros::AsyncSpinner spinner(2);
  spinner.start();
  const ros::WallTime connect_deadline = ros::WallTime::now() + ros::WallDuration(60.0);
  while (ros::ok() && !harness.connected() && ros::WallTime::now() < connect_deadline)
    ros::WallDuration(0.1).sleep();
  ASSERT_TRUE(harness.connected()) << "the pipeline did not connect within 60 s";
  ros::WallDuration(1.0).sleep();
  const int pid = PipelineOutputRecorder::nodePid(ns + "/" + manager);
  ASSERT_GT(pid, 0) << "no pid for " << ns << "/" << manager;

  // Publish at the rate, sampling RSS every 0.25 s (and noting when warm-up ended).
  std::vector<std::pair<int, double>> rss;  // (frames published so far, MiB)
  ros::WallRate rate(rate_hz);
  ros::WallTime next_sample = ros::WallTime::now();
  const ros::WallTime start = ros::WallTime::now();
  for (int i = 0; i < frames && ros::ok(); ++i) {
    const ros::Time stamp(1000.0 + i / rate_hz);
    {
      std::lock_guard<std::mutex> lock(mutex);
      published[stampKey(stamp)] = ros::WallTime::now().toSec();
    }
    harness.publish(frame, stamp);
    if (ros::WallTime::now() >= next_sample) {
      rss.emplace_back(i, rssMiB(pid));
      next_sample += ros::WallDuration(0.25);
    }
    rate.sleep();
  }
  const double publish_s = (ros::WallTime::now() - start).toSec();
  const ros::Time last(1000.0 + (frames - 1) / rate_hz);
  const ros::WallTime drain = ros::WallTime::now() + ros::WallDuration(10.0);
  while (ros::ok() && ros::WallTime::now() < drain) {
    {
      std::lock_guard<std::mutex> lock(mutex);
      if (points_at.count(stampKey(last)) && depth_at.count(stampKey(last)) &&
          disparity_at.count(stampKey(last)))
        break;
    }
    ros::WallDuration(0.05).sleep();
  }
  ros::WallDuration(0.5).sleep();
  rss.emplace_back(frames, rssMiB(pid));
  spinner.stop();

  std::lock_guard<std::mutex> lock(mutex);
  std::vector<double> latency_ms;
  for (const auto& kv : points_at) {
    const auto sent = published.find(kv.first);
    if (sent != published.end()) latency_ms.push_back(1000.0 * (kv.second - sent->second));
  }
  std::vector<double> after_warmup;
  for (const auto& sample : rss)
    if (sample.first >= warmup && sample.second > 0) after_warmup.push_back(sample.second);
  const size_t tenth = std::max<size_t>(1, after_warmup.size() / 10);
  const double rss_early = median({after_warmup.begin(), after_warmup.begin() + std::min(tenth, after_warmup.size())});
  const double rss_late = median({after_warmup.end() - std::min(tenth, after_warmup.size()), after_warmup.end()});
  const double growth = rss_late / rss_early - 1.0;

  std::printf("soak: %d frames of %dx%d at %.0f Hz published in %.1f s (%.1f Hz)\n", frames, rig.width,
              rig.height, rate_hz, publish_s, frames / publish_s);
  std::printf("soak: received disparity %zu, depth %zu, points2 %zu of %d\n", disparity_at.size(),
              depth_at.size(), points_at.size(), frames);
  std::printf("soak: latency publish -> points2: median %.1f ms, p99 %.1f ms, max %.1f ms\n",
              median(latency_ms), percentile(latency_ms, 0.99), percentile(latency_ms, 1.0));
  std::printf("soak: manager RSS after warm-up (%d frames): %.1f MiB, at the end %.1f MiB (%+.1f %%), "
              "%zu samples, max %.1f MiB\n",
              warmup, rss_early, rss_late, 100.0 * growth, after_warmup.size(),
              after_warmup.empty() ? NAN : *std::max_element(after_warmup.begin(), after_warmup.end()));

  for (const auto* at : {&disparity_at, &depth_at, &points_at}) {
    EXPECT_GE(at->size(), min_received * frames);
    EXPECT_TRUE(at->count(stampKey(last))) << "the last frame's output never came: stuck";
  }
  EXPECT_LE(percentile(latency_ms, 1.0), 1000.0 * max_latency_s) << "an output took longer than " << max_latency_s << " s";
  ASSERT_GE(after_warmup.size(), 10u) << "too few RSS samples";
  EXPECT_LE(growth, max_rss_growth) << "resident memory grew after the warm-up";
  EXPECT_TRUE(harness.aliveProblems().empty()) << harness.aliveProblems();
}

}  // namespace
}  // namespace testing_support
}  // namespace embedded_stereo

int main(int argc, char** argv) {
  ::testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "soak_test");
  ros::NodeHandle nh;
  return RUN_ALL_TESTS();
}
