// embedded_stereo/confidence_filter: matching -> disparity (final stereo_msgs/DisparityImage),
// confidence (32FC1 in [0, 1]) and statistics (embedded_stereo/FrameStatistics), through the
// core ConfidenceFilter.
#include <chrono>
#include <memory>
#include <mutex>
#include <string>

#include <boost/bind/bind.hpp>
#include <dynamic_reconfigure/server.h>
#include <nodelet/nodelet.h>
#include <pluginlib/class_list_macros.hpp>
#include <sensor_msgs/Image.h>
#include <stereo_msgs/DisparityImage.h>

#include "embedded_stereo/ConfidenceFilterConfig.h"
#include "embedded_stereo/FrameStatistics.h"
#include "embedded_stereo/Matching.h"
#include "embedded_stereo/core/confidence_filter.h"
#include "embedded_stereo/ros/config_conversion.h"
#include "embedded_stereo/ros/disparity_image_conversion.h"
#include "embedded_stereo/ros/image_conversion.h"
#include "embedded_stereo/ros/matching_conversion.h"
#include "embedded_stereo/ros/message_pool.h"
#include "embedded_stereo/ros/statistics_conversion.h"
#include "embedded_stereo/ros/stereo_geometry.h"
#include "config_guard.h"
#include "max_image_pixels.h"
#include "nodelet_diagnostics.h"
#include "output_queue.h"

namespace embedded_stereo {

using namespace boost::placeholders;  // _1, _2, ... of boost::bind

namespace {

// Says which disparity-nodelet parameter to switch on when an enabled check lacks its plane.
Status checkEvidencePlanes(const EvidenceRequest& needed, const MatchingEvidence& evidence) {
  if (needed.small_window && evidence.small_window_disparity.empty()) {
    return Status::Error("the enabled confidence checks need the small-window disparity: set "
                         "evidence_small_window true on the disparity nodelet");
  }
  if (needed.texture && evidence.texture.empty()) {
    return Status::Error("the enabled confidence checks need the texture plane: set "
                         "evidence_texture true on the disparity nodelet");
  }
  return Status::Ok();
}

}  // namespace

class ConfidenceFilterNodelet : public nodelet::Nodelet {
 private:
  void onInit() override;
  void connectCb();
  void configCb(ConfidenceFilterConfig& config, uint32_t level);
  void matchingCb(const MatchingConstPtr& matching);
  void reject(const std::string& reason);

  std::mutex connect_mutex_;
  ros::Subscriber matching_sub_;
  ros::Publisher disparity_pub_, confidence_pub_, statistics_pub_;

  std::mutex filter_mutex_;
  ConfidenceFilter filter_;
  boost::recursive_mutex config_mutex_;
  std::unique_ptr<dynamic_reconfigure::Server<ConfidenceFilterConfig>> config_server_;
  ConfigGuard<ConfidenceFilterConfig> config_guard_;

  int64_t max_image_pixels_ = kDefaultMaxImagePixels;
  // Per-frame buffers, reused.
  cv::Mat disparity_, confidence_;
  ConfidenceStatistics statistics_;
  // The messages published every frame, written in place.
  MessagePool<stereo_msgs::DisparityImage> disparity_pool_;
  MessagePool<sensor_msgs::Image> confidence_pool_;
  NodeletDiagnostics diagnostics_;
};

void ConfidenceFilterNodelet::onInit() {
  ros::NodeHandle& nh = getNodeHandle();
  ros::NodeHandle& private_nh = getPrivateNodeHandle();
  std::string error;
  max_image_pixels_ = readMaxImagePixels(private_nh, &error);
  if (!error.empty()) NODELET_ERROR("%s", error.c_str());
  diagnostics_.init(nh, private_nh, getName());
  config_server_.reset(
      new dynamic_reconfigure::Server<ConfidenceFilterConfig>(config_mutex_, private_nh));
  config_server_->setCallback(boost::bind(&ConfidenceFilterNodelet::configCb, this, _1, _2));

  ros::SubscriberStatusCallback connect_cb = boost::bind(&ConfidenceFilterNodelet::connectCb, this);
  std::lock_guard<std::mutex> lock(connect_mutex_);
  disparity_pub_ = nh.advertise<stereo_msgs::DisparityImage>("disparity", kOutputQueue, connect_cb, connect_cb);
  confidence_pub_ = nh.advertise<sensor_msgs::Image>("confidence", 1, connect_cb, connect_cb);
  statistics_pub_ = nh.advertise<FrameStatistics>("statistics", 1, connect_cb, connect_cb);
}

void ConfidenceFilterNodelet::connectCb() {
  std::lock_guard<std::mutex> lock(connect_mutex_);
  const bool wanted = disparity_pub_.getNumSubscribers() > 0 ||
                      confidence_pub_.getNumSubscribers() > 0 ||
                      statistics_pub_.getNumSubscribers() > 0;
  if (!wanted) {
    matching_sub_.shutdown();
  } else if (!matching_sub_) {
    matching_sub_ = getNodeHandle().subscribe("matching", 1, &ConfidenceFilterNodelet::matchingCb, this);
  }
}

void ConfidenceFilterNodelet::configCb(ConfidenceFilterConfig& config, uint32_t /*level*/) {
  ConfidenceOptions options;
  Status status = toConfidenceOptions(config, &options);
  std::lock_guard<std::mutex> lock(filter_mutex_);  // also guards the config state below
  if (status) {
    status = filter_.setOptions(options);
  }
  const std::string refusal = config_guard_.update(&config, status, "confidence parameters");
  if (!refusal.empty()) NODELET_ERROR_THROTTLE(1.0, "%s", refusal.c_str());
}

void ConfidenceFilterNodelet::reject(const std::string& reason) {
  NODELET_ERROR_THROTTLE(2.0, "frame skipped: %s", reason.c_str());
  diagnostics_.rejected(reason);
}

void ConfidenceFilterNodelet::matchingCb(const MatchingConstPtr& matching) {
  std::lock_guard<std::mutex> lock(filter_mutex_);
  if (!config_guard_.valid()) return reject("confidence parameters invalid: " + config_guard_.error());
  const auto start = std::chrono::steady_clock::now();
  // `evidence` views the message's planes: `matching` outlives it.
  MatchingEvidence evidence;
  Status status = checkImageSize(matching->disparity.width, matching->disparity.height,
                                 max_image_pixels_, "matching disparity");
  if (status) status = viewMatchingMessage(*matching, &evidence);
  StereoGeometry geometry;
  if (status) {
    const cv::Size size = evidence.disparity.size();
    status = stereoGeometryFromCameraInfo(matching->left_info, matching->right_info, size, size,
                                          &geometry);
  }
  if (status) status = checkEvidencePlanes(filter_.evidenceRequest(), evidence);
  if (status) status = filter_.apply(evidence, &disparity_, &confidence_, &statistics_);
  if (!status) {
    reject(status.message());
    return;
  }
  const float filter_ms =
      std::chrono::duration<float, std::milli>(std::chrono::steady_clock::now() - start).count();
  diagnostics_.computeTime(filter_ms);

  if (disparity_pub_.getNumSubscribers() > 0) {
    const boost::shared_ptr<stereo_msgs::DisparityImage> disparity = disparity_pool_.take();
    DisparityRange range{evidence.min_disparity, evidence.disparity_range, evidence.subpixel};
    status = toDisparityImage(disparity_, geometry, range, matching->header, disparity.get());
    if (status) disparity_pub_.publish(stereo_msgs::DisparityImageConstPtr(disparity));
  }
  if (confidence_pub_.getNumSubscribers() > 0) {
    const boost::shared_ptr<sensor_msgs::Image> confidence = confidence_pool_.take();
    toImageMessage(confidence_, "32FC1", matching->header, confidence.get());
    confidence_pub_.publish(sensor_msgs::ImageConstPtr(confidence));
  }
  if (statistics_pub_.getNumSubscribers() > 0) {
    auto statistics = boost::make_shared<FrameStatistics>();
    toFrameStatistics(statistics_, matching->header, matching->compute_time_ms, filter_ms,
                      matching->backend, statistics.get());
    statistics_pub_.publish(statistics);
  }
  if (!status) {
    reject(status.message());
    return;
  }
  diagnostics_.outputPublished();
}

}  // namespace embedded_stereo

PLUGINLIB_EXPORT_CLASS(embedded_stereo::ConfidenceFilterNodelet, nodelet::Nodelet)
