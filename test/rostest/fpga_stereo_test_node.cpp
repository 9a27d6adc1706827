// rostest node: launch/fpga_stereo.launch (fpga_stereo.test): the emulator's cameras (the test
// pattern, disparity 8 everywhere) matched on the device where they lie, garbage results on
// every 3rd device frame. Checks that
//  - with only `disparity` subscribed, disparities come, the test pattern's 8 px at its valid
//    pixels, and no image is read out of the device (its diagnostics count none);
//  - once left|right/image_rect and points2 are subscribed, the images come with the same
//    stamps, every disparity equals bit for bit the CPU backend + confidence filter (the
//    config's checks) on those images, the frames the device lied about included, and the
//    cloud's points lie at f B / 8 = 2.5 m;
//  - the diagnostics count the pairs the fallback matched and the images read out;
//  - dynamic_reconfigure: a uniqueness ratio set on ~confidence takes effect (the disparities
//    after it equal the CPU's with that ratio), a check the device does not run is refused.
// Private parameters: namespace, config.
#include <gtest/gtest.h>
#include <ros/ros.h>

#include <cmath>
#include <map>
#include <mutex>
#include <string>

#include <cv_bridge/cv_bridge.h>
#include <dynamic_reconfigure/Reconfigure.h>
#include <diagnostic_msgs/DiagnosticArray.h>
#include <sensor_msgs/Image.h>
#include <sensor_msgs/PointCloud2.h>
#include <sensor_msgs/point_cloud2_iterator.h>
#include <stereo_msgs/DisparityImage.h>

#include "embedded_stereo/backends/cpu_backend.h"
#include "embedded_stereo/core/confidence_filter.h"
#include "embedded_stereo/tools/stereo_options.h"

namespace embedded_stereo {
namespace {

class Recorder {
 public:
  explicit Recorder(ros::NodeHandle& nh) {
    diagnostics_ = nh.subscribe<diagnostic_msgs::DiagnosticArray>(
        "/diagnostics", 50, [this](const diagnostic_msgs::DiagnosticArray::ConstPtr& m) {
          std::lock_guard<std::mutex> lock(mutex);
          for (const auto& status : m->status)
            for (const auto& v : status.values) values[status.name + "/" + v.key] = v.value;
        });
  }
  // The nodelet's backend diagnostics value `key` (-1 if none yet).
  double value(const std::string& ns, const std::string& key) {
    std::lock_guard<std::mutex> lock(mutex);
    const auto it = values.find(ns.substr(1) + "/fpga_stereo: backend/" + key);
    return it == values.end() ? -1 : std::atof(it->second.c_str());
  }
  std::mutex mutex;
  std::map<std::string, std::string> values;
  std::map<uint64_t, stereo_msgs::DisparityImage::ConstPtr> disparity;
  std::map<uint64_t, sensor_msgs::Image::ConstPtr> left, right;
  std::map<uint64_t, sensor_msgs::PointCloud2::ConstPtr> points;

 private:
  ros::Subscriber diagnostics_;
};

template <typename Predicate>
bool waitUntil(Predicate done, double timeout_s) {
  const ros::WallTime deadline = ros::WallTime::now() + ros::WallDuration(timeout_s);
  while (ros::ok() && !done()) {
    if (ros::WallTime::now() > deadline) return false;
    ros::WallDuration(0.02).sleep();
  }
  return true;
}

cv::Mat pixels(const sensor_msgs::Image& image) { return cv_bridge::toCvCopy(image)->image; }

// Pixels of `disparity` (geometric, f and T as the rig's: equal to the pixel disparities here)
// that differ from the CPU backend + confidence filter with `options` on `left`, `right`.
int differencesFromCpu(const stereo_msgs::DisparityImage& disparity, const sensor_msgs::Image& left,
                       const sensor_msgs::Image& right, const tools::StereoOptions& options) {
  CpuBackend cpu;
  ConfidenceFilter filter;
  MatchingEvidence e;
  cv::Mat expected, confidence;
  ConfidenceStatistics statistics;
  if (!cpu.configure(options.matcher).ok() || !filter.setOptions(options.confidence).ok() ||
      !cpu.compute(pixels(left), pixels(right), &e).ok() || !filter.apply(e, &expected, &confidence, &statistics).ok()) {
    return -1;
  }
  const cv::Mat d = pixels(disparity.image);
  int differ = 0;
  for (int y = 0; y < d.rows; ++y)
    for (int x = 0; x < d.cols; ++x) {
      const float u = d.at<float>(y, x), v = expected.at<float>(y, x);
      differ += !((std::isnan(u) && std::isnan(v)) || u == v);
    }
  return differ;
}

// Sets parameters of the fpga_stereo nodelet's `server` (matching, confidence) as dynparam does;
// the config the server answers with.
bool reconfigure(const std::string& ns, const std::string& server, const dynamic_reconfigure::Config& config,
                 dynamic_reconfigure::Config* answer) {
  dynamic_reconfigure::Reconfigure srv;
  srv.request.config = config;
  const std::string name = ns + "/fpga_stereo/" + server + "/set_parameters";
  if (!ros::service::waitForService(name, ros::Duration(10)) || !ros::service::call(name, srv)) return false;
  *answer = srv.response.config;
  return true;
}

TEST(FpgaStereo, TheCamerasAreMatchedOnTheDeviceAndTheImagesReadOnlyWhenWanted) {
  ros::NodeHandle nh, pnh("~");
  std::string ns = "/stereo", config;
  pnh.param("namespace", ns, ns);
  pnh.param("config", config, config);
  tools::StereoOptions options;
  ASSERT_TRUE(tools::loadOptionsYamlFile(config, &options).ok()) << config;
  ros::AsyncSpinner spinner(2);
  spinner.start();
  Recorder r(nh);

  // Only the disparity: the pairs are matched, no image crosses the bus.
  ros::Subscriber disparity = nh.subscribe<stereo_msgs::DisparityImage>(
      ns + "/disparity", 10, [&r](const stereo_msgs::DisparityImage::ConstPtr& m) {
        std::lock_guard<std::mutex> lock(r.mutex);
        r.disparity[m->header.stamp.toNSec()] = m;
      });
  ASSERT_TRUE(waitUntil([&] { std::lock_guard<std::mutex> l(r.mutex); return r.disparity.size() >= 6; }, 60.0))
      << "no disparity from fpga_stereo";
  {
    std::lock_guard<std::mutex> lock(r.mutex);
    for (const auto& kv : r.disparity) {
      const stereo_msgs::DisparityImage& m = *kv.second;
      EXPECT_FLOAT_EQ(m.f, 200.0f);
      EXPECT_NEAR(m.T, 0.1, 1e-6);
      const cv::Mat d = pixels(m.image);
      int valid = 0, near = 0;
      for (int y = 0; y < d.rows; ++y)
        for (int x = 0; x < d.cols; ++x) {
          const float v = d.at<float>(y, x);
          if (std::isnan(v)) continue;
          ++valid;
          near += std::fabs(v - 8.0f) <= 0.5f;
        }
      EXPECT_GT(valid, d.rows * d.cols / 3) << "the test pattern is textured";
      EXPECT_GE(near, valid * 95 / 100) << "disparity 8 at " << near << " of " << valid;
    }
  }
  ASSERT_TRUE(waitUntil([&] { return r.value(ns, "pairs on the device") >= 2; }, 10.0));
  EXPECT_EQ(r.value(ns, "pairs read out (images subscribed, or the fallback)"),
            r.value(ns, "pairs on the fallback"))
      << "without image subscribers only the fallback's pairs are read out";

  // The images and the cloud wanted: they come, and every disparity is the CPU's on them.
  auto keep = [&r](std::map<uint64_t, sensor_msgs::Image::ConstPtr>* into) {
    return [&r, into](const sensor_msgs::Image::ConstPtr& m) {
      std::lock_guard<std::mutex> lock(r.mutex);
      (*into)[m->header.stamp.toNSec()] = m;
    };
  };
  ros::Subscriber left = nh.subscribe<sensor_msgs::Image>(ns + "/left/image_rect", 10, keep(&r.left));
  ros::Subscriber right = nh.subscribe<sensor_msgs::Image>(ns + "/right/image_rect", 10, keep(&r.right));
  ros::Subscriber points = nh.subscribe<sensor_msgs::PointCloud2>(
      ns + "/points2", 10, [&r](const sensor_msgs::PointCloud2::ConstPtr& m) {
        std::lock_guard<std::mutex> lock(r.mutex);
        r.points[m->header.stamp.toNSec()] = m;
      });
  auto complete = [&r] {
    int n = 0;
    for (const auto& kv : r.disparity) n += r.left.count(kv.first) && r.right.count(kv.first);
    return n;
  };
  ASSERT_TRUE(waitUntil([&] { std::lock_guard<std::mutex> l(r.mutex); return complete() >= 9 && !r.points.empty(); },
                        60.0))
      << "no images or cloud with the disparity";
  EXPECT_TRUE(waitUntil([&] { return r.value(ns, "pairs on the fallback") > 0; }, 10.0))
      << "garbage:3: the fallback matched some pairs";
  EXPECT_TRUE(waitUntil([&] {
    return r.value(ns, "pairs read out (images subscribed, or the fallback)") > r.value(ns, "pairs on the fallback");
  }, 10.0)) << "the images read out for their subscribers";
  std::unique_lock<std::mutex> lock(r.mutex);
  int compared = 0;
  for (const auto& kv : r.disparity) {
    if (!r.left.count(kv.first) || !r.right.count(kv.first)) continue;
    EXPECT_EQ(differencesFromCpu(*kv.second, *r.left[kv.first], *r.right[kv.first], options), 0)
        << "pair at " << kv.first;
    ++compared;
  }
  EXPECT_GE(compared, 9);
  const sensor_msgs::PointCloud2& cloud = *r.points.begin()->second;
  int finite = 0, at_depth = 0;
  for (sensor_msgs::PointCloud2ConstIterator<float> z(cloud, "z"); z != z.end(); ++z) {
    if (!std::isfinite(*z)) continue;
    ++finite;
    at_depth += std::fabs(*z - 2.5f) < 0.2f;
  }
  EXPECT_GT(finite, 0);
  EXPECT_GE(at_depth, finite * 95 / 100) << "f B / d = 200 * 0.1 / 8";
  lock.unlock();

  // dynamic_reconfigure: a check the device does not run is refused (the server answers with
  // the config kept), a uniqueness ratio of 1 takes effect.
  dynamic_reconfigure::Config texture, ratio, answer;
  dynamic_reconfigure::BoolParameter on;
  on.name = "texture_check";
  on.value = true;
  texture.bools.push_back(on);
  ASSERT_TRUE(reconfigure(ns, "confidence", texture, &answer));
  for (const auto& b : answer.bools)
    if (b.name == "texture_check") EXPECT_FALSE(b.value) << "the texture check is the host's: refused";
  dynamic_reconfigure::DoubleParameter one;
  one.name = "uniqueness_ratio";
  one.value = 1.0;
  ratio.doubles.push_back(one);
  ASSERT_TRUE(reconfigure(ns, "confidence", ratio, &answer));
  const ros::Time changed = ros::Time::now();
  tools::StereoOptions strict = options;
  strict.confidence.uniqueness_ratio = 1.0;
  auto after = [&] {
    int n = 0;
    for (const auto& kv : r.disparity)
      n += kv.first > changed.toNSec() + 500000000ull && r.left.count(kv.first) && r.right.count(kv.first);
    return n;
  };
  ASSERT_TRUE(waitUntil([&] { std::lock_guard<std::mutex> l(r.mutex); return after() >= 3; }, 30.0))
      << "no disparity after the reconfiguration";
  lock.lock();
  for (const auto& kv : r.disparity) {
    if (kv.first <= changed.toNSec() + 500000000ull || !r.left.count(kv.first) || !r.right.count(kv.first)) continue;
    EXPECT_EQ(differencesFromCpu(*kv.second, *r.left[kv.first], *r.right[kv.first], strict), 0)
        << "pair at " << kv.first << " after uniqueness_ratio 1";
    EXPECT_GT(differencesFromCpu(*kv.second, *r.left[kv.first], *r.right[kv.first], options), 0)
        << "the ratio changed the output";
  }
}

}  // namespace
}  // namespace embedded_stereo

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "fpga_stereo_test");
  return RUN_ALL_TESTS();
}
