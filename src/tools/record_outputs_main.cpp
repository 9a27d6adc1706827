// record_outputs: subscribes to the pipeline's outputs (disparity, depth, points2, statistics)
// and, after --frames outputs or when the input stops, writes disparity.png, depth.png,
// points.ply, summary.json and summary.txt into --output-dir. Used by launch/demo.launch.
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <limits>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include <signal.h>
#include <unistd.h>

#include <cv_bridge/cv_bridge.h>
#include <opencv2/imgcodecs.hpp>
#include <ros/ros.h>
#include <sensor_msgs/CameraInfo.h>
#include <sensor_msgs/Image.h>
#include <sensor_msgs/PointCloud2.h>
#include <sensor_msgs/point_cloud2_iterator.h>
#include <stereo_msgs/DisparityImage.h>

#include "embedded_stereo/FrameStatistics.h"
#include "embedded_stereo/core/evaluation/disparity_metrics.h"
#include "embedded_stereo/ros/disparity_image_conversion.h"
#include "embedded_stereo/tools/demo_outputs.h"
#include "embedded_stereo/tools/stereo_options.h"

namespace embedded_stereo {
namespace tools {
namespace {

using Clock = std::chrono::steady_clock;

double msSince(Clock::time_point from, Clock::time_point to) {
  return std::chrono::duration<double, std::milli>(to - from).count();
}

double rateOf(const std::vector<Clock::time_point>& arrivals) {
  if (arrivals.size() < 2) return 0.0;
  return (arrivals.size() - 1) / (msSince(arrivals.front(), arrivals.back()) / 1000.0);
}

struct RecorderArguments {
  std::string output_dir = "output/demo";
  std::string ground_truth;  // disparity PNG of the left view, pixels x gt_scale, 0 unknown
  double gt_scale = 1.0;
  int frames = 10;           // stop after this many disparity and points2 messages
  double timeout_s = 120.0;  // give up after this (wall clock)
  double idle_s = 5.0;       // stop when nothing arrived for this long after the first output
  bool end_launch = false;   // when done, end the roslaunch that started this node
};

class OutputRecorder {
 public:
  OutputRecorder(ros::NodeHandle& nh, const RecorderArguments& args) : args_(args) {
    raw_sub_ = nh.subscribe("left/image_raw", 5, &OutputRecorder::onRaw, this);
    left_info_sub_ = nh.subscribe("left/camera_info", 5, &OutputRecorder::onLeftInfo, this);
    right_info_sub_ = nh.subscribe("right/camera_info", 5, &OutputRecorder::onRightInfo, this);
    disparity_sub_ = nh.subscribe("disparity", 5, &OutputRecorder::onDisparity, this);
    depth_sub_ = nh.subscribe("depth/image_rect", 5, &OutputRecorder::onDepth, this);
    cloud_sub_ = nh.subscribe("points2", 5, &OutputRecorder::onCloud, this);
    statistics_sub_ = nh.subscribe("statistics", 5, &OutputRecorder::onStatistics, this);
  }

  // True once enough outputs arrived, or the input has stopped.
  bool done(Clock::time_point now) const {
    if (summary_.disparity_frames >= args_.frames && summary_.cloud_frames >= args_.frames &&
        summary_.depth_frames >= 1 && summary_.statistics_frames >= 1) {
      return true;
    }
    return summary_.cloud_frames > 0 && msSince(last_message_, now) > 1000.0 * args_.idle_s;
  }

  // Writes every output; returns false if something is missing.
  bool write(const cv::Mat& ground_truth);

 private:
  void touch() { last_message_ = Clock::now(); }
  void onRaw(const sensor_msgs::ImageConstPtr& m) {
    touch();
    ++summary_.input_frames;
    raw_arrivals_.push_back(last_message_);
    raw_arrival_by_stamp_[m->header.stamp.toNSec()] = last_message_;
  }
  void onLeftInfo(const sensor_msgs::CameraInfoConstPtr& m) { left_cx_ = m->P[2]; }
  void onRightInfo(const sensor_msgs::CameraInfoConstPtr& m) { right_cx_ = m->P[2]; }
  void latency(const std_msgs::Header& h, std::vector<double>* out) const {
    const auto it = raw_arrival_by_stamp_.find(h.stamp.toNSec());
    if (it != raw_arrival_by_stamp_.end()) out->push_back(msSince(it->second, Clock::now()));
  }
  void onDisparity(const stereo_msgs::DisparityImageConstPtr& m) {
    touch();
    ++summary_.disparity_frames;
    latency(m->header, &disparity_latency_);
    disparity_ = m;
  }
  void onDepth(const sensor_msgs::ImageConstPtr& m) {
    touch();
    ++summary_.depth_frames;
    depth_ = m;
  }
  void onCloud(const sensor_msgs::PointCloud2ConstPtr& m) {
    touch();
    ++summary_.cloud_frames;
    latency(m->header, &cloud_latency_);
    cloud_arrivals_.push_back(last_message_);
    cloud_ = m;
  }
  void onStatistics(const FrameStatisticsConstPtr& m) {
    touch();
    ++summary_.statistics_frames;
    matching_ms_.push_back(m->matching_time_ms);
    filter_ms_.push_back(m->filter_time_ms);
    summary_.backend = m->backend;
  }

  bool writeDisparity(const cv::Mat& ground_truth);
  bool writeDepth();
  bool writeCloud();

  RecorderArguments args_;
  ros::Subscriber raw_sub_, left_info_sub_, right_info_sub_, disparity_sub_, depth_sub_,
      cloud_sub_, statistics_sub_;
  DemoSummary summary_;
  Clock::time_point last_message_ = Clock::now();
  std::vector<Clock::time_point> raw_arrivals_, cloud_arrivals_;
  std::map<uint64_t, Clock::time_point> raw_arrival_by_stamp_;
  std::vector<double> disparity_latency_, cloud_latency_, matching_ms_, filter_ms_;
  double left_cx_ = 0, right_cx_ = 0;
  stereo_msgs::DisparityImageConstPtr disparity_;
  sensor_msgs::ImageConstPtr depth_;
  sensor_msgs::PointCloud2ConstPtr cloud_;
};

bool OutputRecorder::writeDisparity(const cv::Mat& ground_truth) {
  if (!disparity_) return false;
  cv::Mat geometric;
  const Status s = viewDisparityImage(*disparity_, &geometric);
  if (!s.ok()) {
    ROS_ERROR("record_outputs: disparity: %s", s.message().c_str());
    return false;
  }
  // Back to pixel disparities x_l - x_r, the convention of the ground truth.
  const cv::Mat pixel = geometric + static_cast<float>(left_cx_ - right_cx_);
  summary_.width = pixel.cols;
  summary_.height = pixel.rows;
  summary_.density = static_cast<double>(cv::countNonZero(pixel == pixel)) / pixel.total();
  const double low = disparity_->min_disparity + (left_cx_ - right_cx_);
  const double high = disparity_->max_disparity + (left_cx_ - right_cx_);
  cv::imwrite(args_.output_dir + "/disparity.png", colourMap(pixel, low, high));
  if (!ground_truth.empty()) {
    DisparityMetrics metrics;
    const Status e = evaluateDisparity(pixel, ground_truth, cv::Mat(), 1.0, &metrics);
    if (!e.ok()) {
      ROS_ERROR("record_outputs: ground truth: %s", e.message().c_str());
    } else {
      summary_.has_ground_truth = true;
      summary_.gt_pixels = metrics.evaluated;
      summary_.gt_density = metrics.density;
      summary_.bad_pixel_rate = metrics.bad_rate;
      summary_.mean_abs_error = metrics.mean_abs_error;
    }
  }
  return true;
}

bool OutputRecorder::writeDepth() {
  if (!depth_) return false;
  cv::Mat metres;
  try {
    const cv::Mat depth = cv_bridge::toCvShare(depth_, depth_->encoding)->image;
    if (depth.type() == CV_16UC1) {
      depth.convertTo(metres, CV_32FC1, 0.001);
      metres.setTo(std::numeric_limits<float>::quiet_NaN(), depth == 0);
    } else {
      metres = depth;
    }
  } catch (const cv_bridge::Exception& e) {
    ROS_ERROR("record_outputs: depth: %s", e.what());
    return false;
  }
  double near = 0, far = 1;
  finitePercentiles(metres, 2, 98, &near, &far);
  cv::imwrite(args_.output_dir + "/depth.png", colourMap(metres, near, far, true));
  return true;
}

bool OutputRecorder::writeCloud() {
  if (!cloud_) return false;
  const sensor_msgs::PointCloud2& c = *cloud_;
  cv::Mat xyz(c.height, c.width, CV_32FC3), bgr(c.height, c.width, CV_8UC3);
  try {
    sensor_msgs::PointCloud2ConstIterator<float> x(c, "x"), y(c, "y"), z(c, "z");
    sensor_msgs::PointCloud2ConstIterator<uint8_t> rgb(c, "rgb");  // bytes b, g, r, a
    for (size_t i = 0; i < xyz.total(); ++i, ++x, ++y, ++z, ++rgb) {
      xyz.ptr<cv::Vec3f>()[i] = cv::Vec3f(*x, *y, *z);
      bgr.ptr<cv::Vec3b>()[i] = cv::Vec3b(rgb[0], rgb[1], rgb[2]);
    }
  } catch (const std::exception& e) {
    ROS_ERROR("record_outputs: points2: %s", e.what());
    return false;
  }
  const Status s = writePly(args_.output_dir + "/points.ply", xyz, bgr, &summary_.points);
  if (!s.ok()) ROS_ERROR("record_outputs: %s", s.message().c_str());
  return s.ok();
}

bool OutputRecorder::write(const cv::Mat& ground_truth) {
  const bool disparity_ok = writeDisparity(ground_truth);
  const bool depth_ok = writeDepth();
  const bool cloud_ok = writeCloud();
  summary_.input_rate_hz = rateOf(raw_arrivals_);
  summary_.output_rate_hz = rateOf(cloud_arrivals_);
  summary_.disparity_latency_ms = summarize(disparity_latency_);
  summary_.cloud_latency_ms = summarize(cloud_latency_);
  summary_.matching_time_ms = summarize(matching_ms_);
  summary_.filter_time_ms = summarize(filter_ms_);
  summary_.complete = disparity_ok && depth_ok && cloud_ok && summary_.statistics_frames > 0;
  std::ofstream(args_.output_dir + "/summary.json") << toJson(summary_);
  std::ofstream(args_.output_dir + "/summary.txt") << toText(summary_);
  ROS_INFO("record_outputs: %d disparity frames, density %.3f, bad-pixel rate %.4f; wrote %s",
           summary_.disparity_frames, summary_.density, summary_.bad_pixel_rate,
           args_.output_dir.c_str());
  return summary_.complete;
}

// Ends the roslaunch that started this node as Ctrl-C would (SIGINT to the parent process),
// so that a finished demo shuts down cleanly instead of with roslaunch's red "REQUIRED
// process has died" banner. Does nothing unless the parent is a roslaunch.
void endParentLaunch() {
  const pid_t parent = ::getppid();
  std::ifstream cmdline("/proc/" + std::to_string(parent) + "/cmdline");
  std::string command((std::istreambuf_iterator<char>(cmdline)), std::istreambuf_iterator<char>());
  if (command.find("roslaunch") == std::string::npos) {
    ROS_WARN("record_outputs: --end-launch true, but the parent process is not roslaunch");
    return;
  }
  ::kill(parent, SIGINT);
}

bool parseArguments(const std::vector<std::string>& argv, RecorderArguments* a) {
  for (size_t i = 1; i + 1 < argv.size(); i += 2) {
    const std::string& flag = argv[i];
    const std::string& value = argv[i + 1];
    Status s;
    if (flag == "--output-dir") a->output_dir = value;
    else if (flag == "--ground-truth") a->ground_truth = value;
    else if (flag == "--gt-scale") s = parseDouble(flag, value, &a->gt_scale);
    else if (flag == "--frames") s = parseInt(flag, value, &a->frames);
    else if (flag == "--timeout") s = parseDouble(flag, value, &a->timeout_s);
    else if (flag == "--idle") s = parseDouble(flag, value, &a->idle_s);
    else if (flag == "--end-launch") s = parseBool(flag, value, &a->end_launch);
    else s = Status::Error("unknown flag '" + flag + "'");
    if (!s.ok()) {
      std::cerr << "record_outputs: " << s.message() << "\n";
      return false;
    }
  }
  if (argv.size() % 2 == 0) {
    std::cerr << "record_outputs: every flag needs a value\n";
    return false;
  }
  return a->frames >= 1 && a->timeout_s > 0 && a->gt_scale > 0;
}

}  // namespace
}  // namespace tools
}  // namespace embedded_stereo

int main(int argc, char** argv) {
  using namespace embedded_stereo::tools;
  ros::init(argc, argv, "record_outputs");
  std::vector<std::string> args;
  ros::removeROSArgs(argc, argv, args);
  RecorderArguments arguments;
  if (!parseArguments(args, &arguments)) {
    std::cerr << "usage: record_outputs --output-dir DIR [--ground-truth GT.png] [--gt-scale S]\n"
                 "                      [--frames N] [--timeout SECONDS] [--idle SECONDS]\n"
                 "                      [--end-launch true|false]\n";
    return 2;
  }
  std::error_code mkdir_error;
  std::filesystem::create_directories(arguments.output_dir, mkdir_error);
  if (mkdir_error) {
    std::cerr << "record_outputs: cannot create '" << arguments.output_dir << "'\n";
    return 1;
  }
  cv::Mat ground_truth;
  if (!arguments.ground_truth.empty()) {
    const cv::Mat raw = cv::imread(arguments.ground_truth, cv::IMREAD_UNCHANGED);
    if (raw.empty() || raw.channels() != 1) {
      std::cerr << "record_outputs: cannot read ground truth '" << arguments.ground_truth << "'\n";
      return 2;
    }
    raw.convertTo(ground_truth, CV_32FC1, 1.0 / arguments.gt_scale);  // 0 stays unknown
  }
  ros::NodeHandle nh;
  OutputRecorder recorder(nh, arguments);
  const auto start = Clock::now();
  ros::WallRate loop(50);
  while (ros::ok() && !recorder.done(Clock::now()) &&
         msSince(start, Clock::now()) < 1000.0 * arguments.timeout_s) {
    ros::spinOnce();
    loop.sleep();
  }
  const bool complete = recorder.write(ground_truth);
  if (!complete) ROS_ERROR("record_outputs: not every output arrived (see summary.txt)");
  if (arguments.end_launch) endParentLaunch();
  return complete ? 0 : 1;
}
