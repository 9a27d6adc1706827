// Records what the confidence_filter nodelets of confidence_fill.test publish: for each fill
// mode, <fill_namespace>/<mode>/{disparity, confidence, statistics}, and the pipeline's own
// <pipeline_namespace>/disparity, keyed by the frame index of their stamp in the synthetic
// sequence. Also says when everything is connected and when the last frame has arrived.
#pragma once

#include <XmlRpcValue.h>
#include <ros/ros.h>
#include <sensor_msgs/Image.h>
#include <stereo_msgs/DisparityImage.h>

#include <map>
#include <mutex>
#include <string>
#include <vector>

#include "../support/synthetic_sequence.h"
#include "embedded_stereo/FrameStatistics.h"
#include "embedded_stereo/core/confidence_options.h"
#include "pipeline_output_recorder.h"

namespace embedded_stereo {
namespace testing_support {

// What one filter published, by frame index.
struct FilterRecord {
  std::string mode;                                   // the namespace below fill_namespace
  FillStrategy strategy = FillStrategy::kInvalidate;  // parsed from mode
  bool known_mode = false;                            // mode names a FillStrategy
  TopicRecord<stereo_msgs::DisparityImage> disparity;
  TopicRecord<sensor_msgs::Image> confidence;
  TopicRecord<FrameStatistics> statistics;
};

class FillOutputRecorder {
 public:
  FillOutputRecorder(ros::NodeHandle& nh, const SyntheticSequence& seq,
                     const std::string& pipeline_ns, const std::string& fill_ns,
                     const std::vector<std::string>& modes)
      : seq_(seq), pipeline_ns_(pipeline_ns) {
    for (const std::string& mode : modes) {
      FilterRecord& f = filters[mode];
      f.mode = mode;
      f.known_mode = static_cast<bool>(parseFillStrategy(mode, &f.strategy));
      if (!f.known_mode) continue;  // reported by the tests
      const std::string ns = fill_ns + "/" + mode;
      subscribers_.push_back(subscribe(nh, ns + "/disparity", &f.disparity));
      subscribers_.push_back(subscribe(nh, ns + "/confidence", &f.confidence));
      subscribers_.push_back(subscribe(nh, ns + "/statistics", &f.statistics));
    }
    subscribers_.push_back(subscribe(nh, pipeline_ns + "/disparity", &pipeline_disparity));
  }

  // True once every recorded topic has a publisher and the pipeline's raw images have
  // subscribers (the lazy nodelets subscribe upstream only when someone listens downstream).
  bool connected() const {
    for (const ros::Subscriber& sub : subscribers_)
      if (sub.getNumPublishers() == 0) return false;
    return hasSubscriber(pipeline_ns_ + "/left/image_raw") &&
           hasSubscriber(pipeline_ns_ + "/right/image_raw");
  }

  // True once every recorded topic has the sequence's last frame (a good one).
  bool complete() {
    std::lock_guard<std::mutex> lock(mutex_);
    const int last = static_cast<int>(seq_.frames.size()) - 1;
    if (!pipeline_disparity.by_frame.count(last)) return false;
    for (const auto& kv : filters) {
      const FilterRecord& f = kv.second;
      if (f.known_mode && !(f.disparity.by_frame.count(last) && f.confidence.by_frame.count(last) &&
                            f.statistics.by_frame.count(last)))
        return false;
    }
    return true;
  }

  // Stops recording; the records may be read without locking afterwards.
  void shutdown() {
    for (ros::Subscriber& sub : subscribers_) sub.shutdown();
  }

  std::map<std::string, FilterRecord> filters;  // by mode
  TopicRecord<stereo_msgs::DisparityImage> pipeline_disparity;

 private:
  template <class Msg>
  ros::Subscriber subscribe(ros::NodeHandle& nh, const std::string& topic, TopicRecord<Msg>* r) {
    return nh.subscribe<Msg>(topic, 50, [this, r](const typename Msg::ConstPtr& msg) {
      std::lock_guard<std::mutex> lock(mutex_);
      r->arrival_wall_s.push_back(ros::WallTime::now().toSec());
      const int frame = seq_.frameIndex(static_cast<int64_t>(msg->header.stamp.toNSec()));
      if (frame < 0) return void(++r->unknown_stamps);
      r->duplicates += r->by_frame.count(frame) > 0;
      r->by_frame[frame] = msg;
    });
  }

  // Whether the master lists a subscriber of `topic` (getSystemState).
  static bool hasSubscriber(const std::string& topic) {
    XmlRpc::XmlRpcValue args, result, payload;
    args[0] = ros::this_node::getName();
    if (!ros::master::execute("getSystemState", args, result, payload, false)) return false;
    if (payload.getType() != XmlRpc::XmlRpcValue::TypeArray || payload.size() < 2) return false;
    for (int i = 0; i < payload[1].size(); ++i)
      if (static_cast<std::string>(payload[1][i][0]) == topic && payload[1][i][1].size() > 0)
        return true;
    return false;
  }

  const SyntheticSequence seq_;
  const std::string pipeline_ns_;
  std::mutex mutex_;
  std::vector<ros::Subscriber> subscribers_;
};

}  // namespace testing_support
}  // namespace embedded_stereo
