// Records what the pipeline publishes during a rostest: disparity, points2, depth/image_rect
// and depth/camera_info (and, when asked, the cloud a depth_image_proc point_cloud_xyz nodelet
// makes of the depth), keyed by the frame index of their stamp in the synthetic sequence,
// with wall-clock arrival times.
// Also waits until the pipeline is connected and starts a paused rosbag player.
#pragma once

#include <XmlRpcClient.h>
#include <XmlRpcValue.h>
#include <ros/network.h>
#include <ros/ros.h>
#include <sensor_msgs/CameraInfo.h>
#include <sensor_msgs/Image.h>
#include <sensor_msgs/PointCloud2.h>
#include <std_srvs/SetBool.h>
#include <stereo_msgs/DisparityImage.h>

#include <map>
#include <mutex>
#include <string>
#include <vector>

#include "../support/synthetic_sequence.h"

namespace embedded_stereo {
namespace testing_support {

// Messages of one output topic by frame index, and what arrived with unknown stamps.
template <class Msg>
struct TopicRecord {
  std::map<int, typename Msg::ConstPtr> by_frame;
  std::vector<double> arrival_wall_s;  // arrival of each message, wall seconds
  int unknown_stamps = 0;              // messages whose stamp is no frame of the sequence
  int duplicates = 0;                  // a second message for the same frame
};

class PipelineOutputRecorder {
 public:
  // `depth_points_topic`: the topic of a depth_image_proc cloud to record too ("" = none).
  PipelineOutputRecorder(ros::NodeHandle& nh, const std::string& ns, const SyntheticSequence& seq,
                         const std::string& depth_points_topic = "")
      : seq_(seq), ns_(ns) {
    disparity_sub_ = nh.subscribe<stereo_msgs::DisparityImage>(
        ns + "/disparity", 50,
        [this](const stereo_msgs::DisparityImage::ConstPtr& m) { add(m, &disparity); });
    points_sub_ = nh.subscribe<sensor_msgs::PointCloud2>(
        ns + "/points2", 50,
        [this](const sensor_msgs::PointCloud2::ConstPtr& m) { add(m, &points); });
    depth_sub_ = nh.subscribe<sensor_msgs::Image>(
        ns + "/depth/image_rect", 50, [this](const sensor_msgs::Image::ConstPtr& m) { add(m, &depth); });
    depth_info_sub_ = nh.subscribe<sensor_msgs::CameraInfo>(
        ns + "/depth/camera_info", 50,
        [this](const sensor_msgs::CameraInfo::ConstPtr& m) { add(m, &depth_info); });
    if (!depth_points_topic.empty()) {
      depth_points_sub_ = nh.subscribe<sensor_msgs::PointCloud2>(
          depth_points_topic, 50, [this](const sensor_msgs::PointCloud2::ConstPtr& m) { add(m, &depth_points); });
    }
  }

  // True once every output has a publisher and the raw inputs have subscribers (the lazy
  // nodelets subscribe upstream only when someone listens downstream).
  bool pipelineConnected() const {
    if (disparity_sub_.getNumPublishers() == 0 || points_sub_.getNumPublishers() == 0 ||
        depth_sub_.getNumPublishers() == 0 || depth_info_sub_.getNumPublishers() == 0)
      return false;
    if (depth_points_sub_ && depth_points_sub_.getNumPublishers() == 0) return false;
    for (const char* topic : {"/left/image_raw", "/right/image_raw"})
      if (!hasSubscriber(ns_ + topic)) return false;
    return true;
  }

  // Calls the rosbag player's pause_playback service with false; false if it does not appear
  // within timeout_s (wall clock: with a paused player, simulated time stands still).
  static bool resumePlayer(const std::string& service, double timeout_s) {
    const ros::WallTime deadline = ros::WallTime::now() + ros::WallDuration(timeout_s);
    while (!ros::service::exists(service, false)) {
      if (ros::WallTime::now() > deadline || !ros::ok()) return false;
      ros::WallDuration(0.1).sleep();
    }
    std_srvs::SetBool srv;
    srv.request.data = false;
    return ros::service::call(service, srv);
  }

  // True once every output has the sequence's last frame (a good one).
  bool complete() {
    std::lock_guard<std::mutex> lock(mutex_);
    const int last = static_cast<int>(seq_.frames.size()) - 1;
    return disparity.by_frame.count(last) && points.by_frame.count(last) &&
           depth.by_frame.count(last) && depth_info.by_frame.count(last) &&
           (!depth_points_sub_ || depth_points.by_frame.count(last));
  }

  // Snapshot access; call after stopping the spinner or under no concurrent callbacks.
  std::mutex& mutex() { return mutex_; }
  void shutdown() {
    disparity_sub_.shutdown();
    points_sub_.shutdown();
    depth_sub_.shutdown();
    depth_info_sub_.shutdown();
    depth_points_sub_.shutdown();
  }

  TopicRecord<stereo_msgs::DisparityImage> disparity;
  TopicRecord<sensor_msgs::PointCloud2> points;
  TopicRecord<sensor_msgs::Image> depth;
  TopicRecord<sensor_msgs::CameraInfo> depth_info;
  TopicRecord<sensor_msgs::PointCloud2> depth_points;  // the depth_image_proc cloud, if asked

  // Whether a node answers on its XML-RPC API (as `rosnode ping` does): a crashed node stays
  // registered with the master, so being listed proves nothing.
  static bool nodeAnswers(const std::string& node) { return nodePid(node) > 0; }

  // The process id a node reports on its XML-RPC API (getPid); -1 if it does not answer.
  static int nodePid(const std::string& node) {
    XmlRpc::XmlRpcValue args, result, payload;
    args[0] = ros::this_node::getName();
    args[1] = node;
    if (!ros::master::execute("lookupNode", args, result, payload, false)) return -1;
    std::string host;
    uint32_t port = 0;
    if (!ros::network::splitURI(static_cast<std::string>(payload), host, port)) return -1;
    XmlRpc::XmlRpcClient client(host.c_str(), static_cast<int>(port), "/");
    XmlRpc::XmlRpcValue pid_args, pid_result;
    pid_args[0] = ros::this_node::getName();
    const bool ok = client.execute("getPid", pid_args, pid_result) && !client.isFault() &&
                    pid_result.getType() == XmlRpc::XmlRpcValue::TypeArray &&
                    static_cast<int>(pid_result[0]) == 1;
    client.close();
    return ok ? static_cast<int>(pid_result[2]) : -1;
  }

 private:
  template <class Ptr, class Record>
  void add(const Ptr& msg, Record* record) {
    std::lock_guard<std::mutex> lock(mutex_);
    record->arrival_wall_s.push_back(ros::WallTime::now().toSec());
    const int frame = seq_.frameIndex(static_cast<int64_t>(msg->header.stamp.toNSec()));
    if (frame < 0) {
      ++record->unknown_stamps;
      return;
    }
    if (record->by_frame.count(frame)) ++record->duplicates;
    record->by_frame[frame] = msg;
  }

  // Whether the master lists a subscriber of `topic` (getSystemState).
  static bool hasSubscriber(const std::string& topic) {
    XmlRpc::XmlRpcValue args, result, payload;
    args[0] = ros::this_node::getName();
    if (!ros::master::execute("getSystemState", args, result, payload, false)) return false;
    if (payload.getType() != XmlRpc::XmlRpcValue::TypeArray || payload.size() < 2) return false;
    XmlRpc::XmlRpcValue& subscribers = payload[1];
    for (int i = 0; i < subscribers.size(); ++i) {
      if (static_cast<std::string>(subscribers[i][0]) == topic && subscribers[i][1].size() > 0)
        return true;
    }
    return false;
  }

  const SyntheticSequence seq_;
  const std::string ns_;
  std::mutex mutex_;
  ros::Subscriber disparity_sub_, points_sub_, depth_sub_, depth_info_sub_, depth_points_sub_;
};

}  // namespace testing_support
}  // namespace embedded_stereo
