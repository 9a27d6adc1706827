// rostest node: the pipeline's nodelets (rectify calibrated, disparity, confidence_filter,
// point_cloud) loaded into THIS process with nodelet::Loader, so that its subscribers get the
// very messages the nodelets publish (intra-process: the shared pointer, no copy), as any other
// nodelet in the same manager does. The nodelets reuse their output messages once nobody holds
// them (MessagePool); this checks that a message somebody holds never changes:
//   - it holds the first kHeld frames' outputs (more than a pool keeps) with a deep copy of
//     each taken on arrival, plays kFrames frames of two different scenes in turn, and then
//     compares every held message with its copy;
//   - every later frame of the same scene gives the same content as the first (a reused
//     message is rewritten whole, nothing is left of the other scene);
//   - messages were reused at all (some later message has the address of an earlier one that
//     was let go), or the first two checks would test nothing.
#include <gtest/gtest.h>
#include <nodelet/loader.h>
#include <ros/ros.h>
#include <sensor_msgs/CameraInfo.h>
#include <sensor_msgs/Image.h>
#include <sensor_msgs/PointCloud2.h>
#include <stereo_msgs/DisparityImage.h>

#include <condition_variable>
#include <map>
#include <mutex>
#include <set>
#include <string>
#include <vector>

#include "embedded_stereo/Matching.h"
#include "synthetic_messages.h"

namespace embedded_stereo {
namespace testing_support {
namespace {

constexpr int kFrames = 16;
constexpr int kHeld = 6;  // frames whose outputs are held to the end: more than a pool keeps
constexpr int kFirstStamp = 1000;  // frame i is stamped kFirstStamp + i seconds

// One output topic: what arrived, by frame (the stamp's seconds are the frame index).
template <class M>
struct Recorded {
  using ConstPtr = boost::shared_ptr<const M>;
  std::mutex mutex;
  std::map<int, ConstPtr> held;  // frames < kHeld: the message itself
  std::map<int, M> copies;       // every frame: a deep copy taken on arrival
  std::set<const M*> released;   // addresses of messages let go (frames >= kHeld)
  int reused = 0;                // later messages at such an address
  bool warm = false;             // a warm-up frame (stamp before kFirstStamp) came through

  void add(const ConstPtr& m) {
    std::lock_guard<std::mutex> lock(mutex);
    const int frame = static_cast<int>(m->header.stamp.sec) - kFirstStamp;
    if (frame < 0) {
      warm = true;
      return;
    }
    if (copies.count(frame)) return;
    copies[frame] = *m;
    if (frame < kHeld) {
      held[frame] = m;
    } else {
      reused += released.count(m.get()) > 0;
      released.insert(m.get());
    }
  }
  int count() {
    std::lock_guard<std::mutex> lock(mutex);
    return static_cast<int>(copies.size());
  }
  bool warmedUp() {
    std::lock_guard<std::mutex> lock(mutex);
    return warm;
  }
};

// Content without the header (stamps differ from frame to frame).
const std::vector<uint8_t>& payload(const sensor_msgs::PointCloud2& m) { return m.data; }
const std::vector<uint8_t>& payload(const stereo_msgs::DisparityImage& m) { return m.image.data; }
const std::vector<uint8_t>& payload(const sensor_msgs::Image& m) { return m.data; }
std::vector<uint8_t> payload(const Matching& m) {
  std::vector<uint8_t> all;
  for (const sensor_msgs::Image* plane : {&m.disparity, &m.best_disparity, &m.best_cost, &m.second_disparity,
                                          &m.second_cost, &m.right_disparity}) {
    all.insert(all.end(), plane->data.begin(), plane->data.end());
  }
  return all;
}

template <class M>
ros::Subscriber record(ros::NodeHandle& nh, const std::string& topic, Recorded<M>* r) {
  using Callback = boost::function<void(const boost::shared_ptr<const M>&)>;
  return nh.subscribe<M>(topic, 20, Callback([r](const boost::shared_ptr<const M>& m) { r->add(m); }));
}

template <class M>
void expectHeldUnchanged(Recorded<M>& r, const char* topic) {
  std::lock_guard<std::mutex> lock(r.mutex);
  EXPECT_EQ(static_cast<int>(r.held.size()), kHeld) << topic << ": held frames that arrived";
  for (const auto& kv : r.held) {
    EXPECT_TRUE(*kv.second == r.copies.at(kv.first))
        << topic << " of frame " << kv.first << " changed while it was held";
  }
}

template <class M>
void expectScenesRepeat(Recorded<M>& r, const char* topic) {
  std::lock_guard<std::mutex> lock(r.mutex);
  for (int scene = 0; scene < 2; ++scene) {
    const auto first = r.copies.find(scene);
    ASSERT_NE(first, r.copies.end()) << topic << ": frame " << scene << " never arrived";
    for (const auto& kv : r.copies) {
      if (kv.first % 2 != scene) continue;
      EXPECT_TRUE(payload(kv.second) == payload(first->second))
          << topic << " of frame " << kv.first << " differs from frame " << scene << " (same scene)";
    }
  }
  const auto a = r.copies.find(0), b = r.copies.find(1);
  if (a != r.copies.end() && b != r.copies.end()) {
    EXPECT_FALSE(payload(a->second) == payload(b->second)) << topic << ": the two scenes gave the same output";
  }
}

TEST(HeldMessages, NeverChangeAndAreRewrittenWhole) {
  ros::NodeHandle nh("stereo");
  // Two scenes: the box at two depths, different textures.
  SyntheticRig rig;
  SyntheticSceneGeometry near_box, far_box;
  far_box.box_depth = 2.6;
  far_box.texture_seed = 7u;
  const StereoMessages scenes[2] = {goodStereoMessages(rig, renderSyntheticScene(rig, near_box)),
                                    goodStereoMessages(rig, renderSyntheticScene(rig, far_box))};

  Recorded<sensor_msgs::PointCloud2> points;
  Recorded<stereo_msgs::DisparityImage> disparity;
  Recorded<Matching> matching;
  Recorded<sensor_msgs::Image> rectified, mono, depth;
  const std::vector<ros::Subscriber> subs{record(nh, "points2", &points),
                                          record(nh, "disparity", &disparity),
                                          record(nh, "matching", &matching),
                                          record(nh, "left/image_rect_color", &rectified),
                                          record(nh, "left/image_rect", &mono),
                                          record(nh, "depth/image_rect", &depth)};

  ros::Publisher left_pub = nh.advertise<sensor_msgs::Image>("left/image_raw", 1);
  ros::Publisher right_pub = nh.advertise<sensor_msgs::Image>("right/image_raw", 1);
  ros::Publisher left_info_pub = nh.advertise<sensor_msgs::CameraInfo>("left/camera_info", 1);
  ros::Publisher right_info_pub = nh.advertise<sensor_msgs::CameraInfo>("right/camera_info", 1);

  ros::param::set("/stereo/rectify/mode", "calibrated");
  nodelet::Loader loader(false);
  for (const char* name : {"rectify", "disparity", "confidence_filter", "point_cloud"}) {
    ASSERT_TRUE(loader.load(std::string("/stereo/") + name, std::string("embedded_stereo/") + name, {}, {}))
        << "nodelet " << name << " did not load";
  }
  ros::AsyncSpinner spinner(2);
  spinner.start();
  const ros::WallTime connect_deadline = ros::WallTime::now() + ros::WallDuration(30.0);
  while (ros::ok() && (left_pub.getNumSubscribers() == 0 || right_info_pub.getNumSubscribers() == 0) &&
         ros::WallTime::now() < connect_deadline) {
    ros::WallDuration(0.05).sleep();
  }
  ASSERT_GT(left_pub.getNumSubscribers(), 0u) << "the chain never subscribed to left/image_raw";

  auto publish = [&](const StereoMessages& scene, const ros::Time& stamp) {
    StereoMessages m = scene;
    m.left.header.stamp = m.right.header.stamp = m.left_info.header.stamp = m.right_info.header.stamp = stamp;
    left_info_pub.publish(m.left_info);
    right_info_pub.publish(m.right_info);
    left_pub.publish(m.left);
    right_pub.publish(m.right);
  };
  // Warm-up frames until one comes through every output: the chain connects itself link by
  // link as subscribers appear downstream.
  const ros::WallTime warm_deadline = ros::WallTime::now() + ros::WallDuration(30.0);
  for (int i = 0; ros::ok() && ros::WallTime::now() < warm_deadline; ++i) {
    if (points.warmedUp() && disparity.warmedUp() && matching.warmedUp() && rectified.warmedUp() &&
        mono.warmedUp() && depth.warmedUp()) {
      break;
    }
    publish(scenes[0], ros::Time(kFirstStamp - 100 + i % 50, 0));
    ros::WallDuration(0.2).sleep();
  }
  ASSERT_TRUE(points.warmedUp() && depth.warmedUp()) << "no warm-up frame came through within 30 s";
  ros::WallDuration(0.5).sleep();

  // One frame at a time: the next once this one's cloud has arrived.
  for (int frame = 0; frame < kFrames; ++frame) {
    publish(scenes[frame % 2], ros::Time(kFirstStamp + frame, 0));
    const ros::WallTime deadline = ros::WallTime::now() + ros::WallDuration(10.0);
    while (ros::ok() && (points.count() <= frame || depth.count() <= frame) && ros::WallTime::now() < deadline) {
      ros::WallDuration(0.01).sleep();
    }
    ASSERT_GT(points.count(), frame) << "frame " << frame << ": no points2 within 10 s";
  }
  ros::WallDuration(0.5).sleep();
  spinner.stop();

  expectHeldUnchanged(points, "points2");
  expectHeldUnchanged(disparity, "disparity");
  expectHeldUnchanged(matching, "matching");
  expectHeldUnchanged(rectified, "left/image_rect_color");
  expectHeldUnchanged(mono, "left/image_rect");
  expectHeldUnchanged(depth, "depth/image_rect");
  expectScenesRepeat(points, "points2");
  expectScenesRepeat(disparity, "disparity");
  expectScenesRepeat(matching, "matching");
  expectScenesRepeat(rectified, "left/image_rect_color");
  expectScenesRepeat(mono, "left/image_rect");
  expectScenesRepeat(depth, "depth/image_rect");
  // The pools were used: without reuse, the checks above would hold trivially.
  EXPECT_GT(points.reused, 0) << "no points2 message was ever reused";
  EXPECT_GT(matching.reused, 0) << "no matching message was ever reused";
  EXPECT_GT(rectified.reused, 0) << "no rectified image was ever reused";
  loader.clear();
}

}  // namespace
}  // namespace testing_support
}  // namespace embedded_stereo

int main(int argc, char** argv) {
  ::testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "held_messages_test");
  ros::NodeHandle nh;
  return RUN_ALL_TESTS();
}
