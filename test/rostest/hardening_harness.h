// The hardening rostest's view of a running pipeline (issue 7): publishes frames on the raw
// topics, records every output by stamp, the rectified images, /rosout and /diagnostics,
// asks whether the manager and every nodelet are alive, and switches the prefilter through
// dynamic_reconfigure, as `dynparam set` does.
#pragma once

#include <dynamic_reconfigure/Reconfigure.h>
#include <diagnostic_msgs/DiagnosticArray.h>
#include <nodelet/NodeletList.h>
#include <ros/ros.h>
#include <rosgraph_msgs/Log.h>
#include <sensor_msgs/CameraInfo.h>
#include <sensor_msgs/Image.h>
#include <sensor_msgs/PointCloud2.h>
#include <stereo_msgs/DisparityImage.h>

#include <algorithm>
#include <map>
#include <mutex>
#include <string>
#include <vector>

#include "hardening_frames.h"
#include "pipeline_output_recorder.h"

namespace embedded_stereo {
namespace testing_support {

// Stamps are keyed in nanoseconds.
inline int64_t stampKey(const ros::Time& t) { return static_cast<int64_t>(t.toNSec()); }

class HardeningHarness {
 public:
  // `keep_messages` false: outputs are subscribed (the pipeline runs) but not kept (a soak).
  HardeningHarness(ros::NodeHandle& nh, const std::string& ns, const std::string& manager,
                   bool keep_messages = true)
      : nh_(nh), ns_(ns), manager_(manager), keep_messages_(keep_messages) {
    for (const char* side : {"left", "right"}) {
      image_pubs_.push_back(nh.advertise<sensor_msgs::Image>(ns + "/" + side + "/image_raw", 4));
      info_pubs_.push_back(nh.advertise<sensor_msgs::CameraInfo>(ns + "/" + side + "/camera_info", 4));
    }
    subs_.push_back(nh.subscribe<stereo_msgs::DisparityImage>(
        ns + "/disparity", 10, [this](const stereo_msgs::DisparityImage::ConstPtr& m) { keep(m, &disparity_); }));
    subs_.push_back(nh.subscribe<sensor_msgs::PointCloud2>(
        ns + "/points2", 4, [this](const sensor_msgs::PointCloud2::ConstPtr& m) { keep(m, &points_); }));
    subs_.push_back(nh.subscribe<sensor_msgs::Image>(
        ns + "/depth/image_rect", 10, [this](const sensor_msgs::Image::ConstPtr& m) { keep(m, &depth_); }));
    subs_.push_back(nh.subscribe<sensor_msgs::Image>(
        ns + "/left/image_rect", 10, [this](const sensor_msgs::Image::ConstPtr& m) { keep(m, &left_rect_); }));
    subs_.push_back(nh.subscribe<sensor_msgs::Image>(
        ns + "/right/image_rect", 10, [this](const sensor_msgs::Image::ConstPtr& m) { keep(m, &right_rect_); }));
    subs_.push_back(nh.subscribe<rosgraph_msgs::Log>("/rosout", 200, [this](const rosgraph_msgs::Log::ConstPtr& m) {
      std::lock_guard<std::mutex> lock(mutex_);
      logs_.push_back(m);
    }));
    subs_.push_back(nh.subscribe<diagnostic_msgs::DiagnosticArray>(
        "/diagnostics", 50, [this](const diagnostic_msgs::DiagnosticArray::ConstPtr& m) {
          std::lock_guard<std::mutex> lock(mutex_);
          for (const auto& status : m->status) diagnostics_[status.name] = status;
        }));
  }

  // True once the lazily subscribing pipeline listens to all four raw topics and every
  // output has a publisher.
  bool connected() const {
    for (const auto& p : image_pubs_) if (p.getNumSubscribers() == 0) return false;
    for (const auto& p : info_pubs_) if (p.getNumSubscribers() == 0) return false;
    for (size_t i = 0; i < 3; ++i) if (subs_[i].getNumPublishers() == 0) return false;
    return true;
  }

  // Publishes a frame at `stamp`: left image, left info, right image, right info.
  void publish(StereoFrameMessages frame, const ros::Time& stamp) {
    frame.left.header.stamp = frame.left_info.header.stamp = stamp;
    const ros::Time right = stamp + ros::Duration(frame.right_stamp_offset);
    frame.right.header.stamp = frame.right_info.header.stamp = right;
    image_pubs_[0].publish(frame.left);
    info_pubs_[0].publish(frame.left_info);
    if (frame.left_only) return;
    image_pubs_[1].publish(frame.right);
    info_pubs_[1].publish(frame.right_info);
  }

  // Waits (wall clock) until disparity, points2, depth and the left rectified image of
  // `stamp` and the right one of `right_stamp` (`stamp` if zero) arrived; false on timeout.
  // Gives up early when the manager stops answering (it died: nothing more will come).
  bool waitForOutputs(const ros::Time& stamp, double timeout_s, ros::Time right_stamp = ros::Time()) {
    if (right_stamp.isZero()) right_stamp = stamp;
    const ros::WallTime deadline = ros::WallTime::now() + ros::WallDuration(timeout_s);
    ros::WallTime next_liveness = ros::WallTime::now() + ros::WallDuration(2.0);
    while (ros::ok() && ros::WallTime::now() < deadline) {
      if (ros::WallTime::now() > next_liveness) {
        if (!managerAnswers()) return false;
        next_liveness = ros::WallTime::now() + ros::WallDuration(2.0);
      }
      {
        std::lock_guard<std::mutex> lock(mutex_);
        const int64_t k = stampKey(stamp);
        if (disparity_.count(k) && points_.count(k) && depth_.count(k) && left_rect_.count(k) &&
            right_rect_.count(stampKey(right_stamp)))
          return true;
      }
      ros::WallDuration(0.02).sleep();
    }
    return false;
  }

  // Outputs (disparity, points2, depth) published with `stamp`.
  int outputsAt(const ros::Time& stamp) {
    std::lock_guard<std::mutex> lock(mutex_);
    const int64_t k = stampKey(stamp);
    return static_cast<int>(disparity_.count(k) + points_.count(k) + depth_.count(k));
  }

  stereo_msgs::DisparityImage::ConstPtr disparity(const ros::Time& t) { return find(disparity_, t); }
  sensor_msgs::PointCloud2::ConstPtr points(const ros::Time& t) { return find(points_, t); }
  sensor_msgs::Image::ConstPtr depth(const ros::Time& t) { return find(depth_, t); }
  sensor_msgs::Image::ConstPtr leftRect(const ros::Time& t) { return find(left_rect_, t); }
  sensor_msgs::Image::ConstPtr rightRect(const ros::Time& t) { return find(right_rect_, t); }

  // Drops what was recorded for `stamp` (large frames).
  void forget(const ros::Time& t) {
    std::lock_guard<std::mutex> lock(mutex_);
    const int64_t k = stampKey(t);
    disparity_.erase(k), points_.erase(k), depth_.erase(k), left_rect_.erase(k), right_rect_.erase(k);
  }

  // /rosout: the number of messages so far, and those since `from` at `level` or above whose
  // text holds `words` (optionally only from `file`, a file name ending).
  size_t logCount() {
    std::lock_guard<std::mutex> lock(mutex_);
    return logs_.size();
  }
  std::vector<std::string> logsSince(size_t from, uint8_t level, const std::string& words,
                                     const std::string& file = "") {
    std::lock_guard<std::mutex> lock(mutex_);
    std::vector<std::string> found;
    for (size_t i = from; i < logs_.size(); ++i) {
      const auto& m = *logs_[i];
      if (m.level < level || m.msg.find(words) == std::string::npos) continue;
      if (!file.empty() && (m.file.size() < file.size() ||
                            m.file.compare(m.file.size() - file.size(), file.size(), file) != 0))
        continue;
      found.push_back(m.msg);
    }
    return found;
  }
  // Waits until such a message is there; returns them.
  std::vector<std::string> waitForLog(size_t from, uint8_t level, const std::string& words,
                                      double timeout_s, const std::string& file = "") {
    const ros::WallTime deadline = ros::WallTime::now() + ros::WallDuration(timeout_s);
    std::vector<std::string> found;
    while (ros::ok() && (found = logsSince(from, level, words, file)).empty() &&
           ros::WallTime::now() < deadline)
      ros::WallDuration(0.05).sleep();
    return found;
  }

  // The value of `key` in the newest diagnostics status `task` of a nodelet: diagnostic_updater
  // names it "<node name without its leading slash>: <task>" (tasks: processing, backend).
  std::string diagnostic(const std::string& nodelet, const std::string& key, const std::string& task = "processing") {
    std::lock_guard<std::mutex> lock(mutex_);
    const auto it = diagnostics_.find((ns_ + "/" + nodelet).substr(1) + ": " + task);
    if (it == diagnostics_.end()) return "";
    for (const auto& value : it->second.values)
      if (value.key == key) return value.value;
    return "";
  }
  // The summary message of that status ("" if none yet).
  std::string diagnosticSummary(const std::string& nodelet, const std::string& task) {
    std::lock_guard<std::mutex> lock(mutex_);
    const auto it = diagnostics_.find((ns_ + "/" + nodelet).substr(1) + ": " + task);
    return it == diagnostics_.end() ? "" : it->second.message;
  }
  // Waits until that value reads as a number >= `least`; returns the last value read.
  double waitForDiagnostic(const std::string& nodelet, const std::string& key, double least,
                           double timeout_s, const std::string& task = "processing") {
    const ros::WallTime deadline = ros::WallTime::now() + ros::WallDuration(timeout_s);
    double value = -1;
    while (ros::ok() && ros::WallTime::now() < deadline) {
      const std::string text = diagnostic(nodelet, key, task);
      value = text.empty() ? -1 : std::atof(text.c_str());
      if (value >= least) break;
      ros::WallDuration(0.1).sleep();
    }
    return value;
  }

  bool managerAnswers() const { return PipelineOutputRecorder::nodeAnswers(ns_ + "/" + manager_); }

  // "" if the manager and the four loader nodes answer and the manager lists all four
  // nodelets; else what is wrong.
  std::string aliveProblems() {
    std::string problems;
    for (const char* node : {"", "rectify", "disparity", "confidence_filter", "point_cloud"}) {
      const std::string name = ns_ + "/" + (*node ? node : manager_.c_str());
      if (!PipelineOutputRecorder::nodeAnswers(name)) problems += name + " does not answer; ";
    }
    nodelet::NodeletList list;
    if (!ros::service::call(ns_ + "/" + manager_ + "/list", list)) {
      problems += "the manager's list service failed; ";
    } else {
      for (const char* n : {"rectify", "disparity", "confidence_filter", "point_cloud"}) {
        const std::string name = ns_ + "/" + n;
        if (std::find(list.response.nodelets.begin(), list.response.nodelets.end(), name) ==
            list.response.nodelets.end())
          problems += "the manager no longer has " + name + " loaded; ";
      }
    }
    return problems;
  }

  // Sets a string parameter of the disparity nodelet through its set_parameters service.
  bool setDisparityParameter(const std::string& name, const std::string& value) {
    dynamic_reconfigure::Reconfigure srv;
    dynamic_reconfigure::StrParameter p;
    p.name = name;
    p.value = value;
    srv.request.config.strs.push_back(p);
    if (!ros::service::waitForService(ns_ + "/disparity/set_parameters", ros::Duration(10))) return false;
    if (!ros::service::call(ns_ + "/disparity/set_parameters", srv)) return false;
    for (const auto& s : srv.response.config.strs)
      if (s.name == name) return s.value == value;
    return false;
  }

 private:
  template <class Ptr, class Map>
  void keep(const Ptr& m, Map* map) {
    if (!keep_messages_) return;
    std::lock_guard<std::mutex> lock(mutex_);
    (*map)[stampKey(m->header.stamp)] = m;
  }
  template <class Map>
  typename Map::mapped_type find(Map& map, const ros::Time& t) {
    std::lock_guard<std::mutex> lock(mutex_);
    const auto it = map.find(stampKey(t));
    return it == map.end() ? typename Map::mapped_type() : it->second;
  }

  ros::NodeHandle nh_;
  const std::string ns_, manager_;
  const bool keep_messages_;
  std::vector<ros::Publisher> image_pubs_, info_pubs_;
  std::vector<ros::Subscriber> subs_;
  std::mutex mutex_;
  std::map<int64_t, stereo_msgs::DisparityImage::ConstPtr> disparity_;
  std::map<int64_t, sensor_msgs::PointCloud2::ConstPtr> points_;
  std::map<int64_t, sensor_msgs::Image::ConstPtr> depth_, left_rect_, right_rect_;
  std::vector<rosgraph_msgs::Log::ConstPtr> logs_;
  std::map<std::string, diagnostic_msgs::DiagnosticStatus> diagnostics_;
};

}  // namespace testing_support
}  // namespace embedded_stereo
