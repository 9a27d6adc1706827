// embedded_stereo/disparity: synchronized left|right/image_rect + left|right/camera_info ->
// disparity_raw (stereo_msgs/DisparityImage, winner-take-all) and matching (evidence), with the
// matching backend loaded through pluginlib.
#include <chrono>
#include <cmath>
#include <memory>
#include <mutex>
#include <string>

#include <boost/bind/bind.hpp>
#include <dynamic_reconfigure/server.h>
#include <image_transport/image_transport.h>
#include <image_transport/subscriber_filter.h>
#include <message_filters/subscriber.h>
#include <nodelet/nodelet.h>
#include <pluginlib/class_list_macros.hpp>
#include <pluginlib/class_loader.hpp>
#include <sensor_msgs/CameraInfo.h>
#include <sensor_msgs/Image.h>
#include <stereo_msgs/DisparityImage.h>

#include "embedded_stereo/DisparityConfig.h"
#include "embedded_stereo/Matching.h"
#include "embedded_stereo/backends/stereo_backend.h"
#include "embedded_stereo/ros/config_conversion.h"
#include "embedded_stereo/ros/disparity_image_conversion.h"
#include "embedded_stereo/ros/image_conversion.h"
#include "embedded_stereo/ros/matching_conversion.h"
#include "embedded_stereo/ros/message_pool.h"
#include "embedded_stereo/ros/stereo_geometry.h"
#include "config_guard.h"
#include "input_sync.h"
#include "max_image_pixels.h"
#include "nodelet_diagnostics.h"

namespace embedded_stereo {

using namespace boost::placeholders;  // _1, _2, ... of boost::bind

using sensor_msgs::CameraInfo;
using sensor_msgs::CameraInfoConstPtr;
using sensor_msgs::Image;
using sensor_msgs::ImageConstPtr;

class DisparityNodelet : public nodelet::Nodelet {
 private:
  void onInit() override;
  void loadBackend(const std::string& name);
  void connectCb();
  EvidenceRequest evidenceRequest(const DisparityConfig& config);
  void configCb(DisparityConfig& config, uint32_t level);
  void imageCb(const ImageConstPtr& left, const CameraInfoConstPtr& left_info,
               const ImageConstPtr& right, const CameraInfoConstPtr& right_info);
  // Grey, geometry-checked inputs and the backend's evidence; false (with the reason) on bad input.
  // Checks the pair and matches it into evidence_, whose planes it points at `into`'s.
  Status match(const Image& left, const CameraInfo& left_info, const Image& right,
               const CameraInfo& right_info, Matching* into, StereoGeometry* geometry);
  void reject(const std::string& reason);

  std::unique_ptr<image_transport::ImageTransport> it_;
  image_transport::SubscriberFilter left_sub_, right_sub_;
  message_filters::Subscriber<CameraInfo> left_info_sub_, right_info_sub_;
  InputSync<Image, CameraInfo, Image, CameraInfo> sync_;
  int queue_size_ = 5;
  double sync_tolerance_ = 0.01;
  int64_t max_image_pixels_ = kDefaultMaxImagePixels;
  std::mutex connect_mutex_;
  ros::Publisher disparity_pub_, matching_pub_;

  // Backend and its configuration (the loader must outlive the backend it created).
  std::mutex backend_mutex_;
  std::string backend_name_;
  std::unique_ptr<pluginlib::ClassLoader<StereoBackend>> loader_;
  pluginlib::UniquePtr<StereoBackend> backend_;
  boost::recursive_mutex config_mutex_;
  std::unique_ptr<dynamic_reconfigure::Server<DisparityConfig>> config_server_;
  ConfigGuard<DisparityConfig> config_guard_;

  // Per-frame buffers, reused; never views of an input message (it is freed after its frame).
  cv::Mat left_grey_buffer_, right_grey_buffer_, float_disparity_;
  // The backend's output: its planes view the planes of a Matching message from the pool
  // (matchIntoMessage), so the backend computes straight into the message published on
  // `matching`; they are pointed at the next frame's message before the next match.
  MatchingEvidence evidence_;
  MessagePool<Matching> matching_pool_;
  MessagePool<stereo_msgs::DisparityImage> disparity_pool_;
  NodeletDiagnostics diagnostics_;
};

void DisparityNodelet::onInit() {
  ros::NodeHandle& nh = getNodeHandle();
  ros::NodeHandle& private_nh = getPrivateNodeHandle();
  it_.reset(new image_transport::ImageTransport(nh));
  bool approximate_sync = false;
  private_nh.param("approximate_sync", approximate_sync, false);
  private_nh.param("queue_size", queue_size_, 5);
  private_nh.param("sync_tolerance", sync_tolerance_, 0.01);
  private_nh.param("backend", backend_name_, std::string("embedded_stereo/cpu"));
  if (queue_size_ < 1) {
    NODELET_ERROR("queue_size %d refused: must be >= 1; using 5", queue_size_);
    queue_size_ = 5;
  }
  std::string error;
  max_image_pixels_ = readMaxImagePixels(private_nh, &error);
  if (!error.empty()) NODELET_ERROR("%s", error.c_str());
  sync_.connect(approximate_sync, queue_size_, left_sub_, left_info_sub_, right_sub_, right_info_sub_,
                {"left/image_rect", "left/camera_info", "right/image_rect", "right/camera_info"},
                boost::bind(&DisparityNodelet::imageCb, this, _1, _2, _3, _4),
                [this](const std::string& warning) { NODELET_WARN("%s", warning.c_str()); });
  diagnostics_.init(nh, private_nh, getName());
  diagnostics_.setSyncSource([this] { return sync_.statistics(); });
  loadBackend(backend_name_);
  // The backend object lives as long as the nodelet; its status() has a lock of its own.
  if (backend_) {
    StereoBackend* backend = backend_.get();
    diagnostics_.setBackendSource([backend] { return backend->status(); });
  }

  config_server_.reset(new dynamic_reconfigure::Server<DisparityConfig>(config_mutex_, private_nh));
  config_server_->setCallback(boost::bind(&DisparityNodelet::configCb, this, _1, _2));

  ros::SubscriberStatusCallback connect_cb = boost::bind(&DisparityNodelet::connectCb, this);
  std::lock_guard<std::mutex> lock(connect_mutex_);
  disparity_pub_ = nh.advertise<stereo_msgs::DisparityImage>("disparity_raw", 1, connect_cb, connect_cb);
  matching_pub_ = nh.advertise<Matching>("matching", 1, connect_cb, connect_cb);
}

void DisparityNodelet::loadBackend(const std::string& name) {
  std::lock_guard<std::mutex> lock(backend_mutex_);
  try {
    loader_.reset(new pluginlib::ClassLoader<StereoBackend>("embedded_stereo",
                                                            "embedded_stereo::StereoBackend"));
    backend_ = loader_->createUniqueInstance(name);
    // The backend's own settings, as far as they are given (the FPGA backend's device,
    // fallback, device_timeout, verify_pixels).
    BackendSettings settings;
    ros::NodeHandle& private_nh = getPrivateNodeHandle();
    for (const char* key : {"device", "fallback", "device_timeout", "verify_pixels"}) {
      XmlRpc::XmlRpcValue value;
      if (!private_nh.getParam(key, value)) continue;
      if (value.getType() == XmlRpc::XmlRpcValue::TypeString) {
        settings[key] = static_cast<std::string>(value);
      } else if (value.getType() == XmlRpc::XmlRpcValue::TypeDouble) {
        settings[key] = std::to_string(static_cast<double>(value));
      } else if (value.getType() == XmlRpc::XmlRpcValue::TypeInt) {
        settings[key] = std::to_string(static_cast<int>(value));
      } else {
        settings[key] = "(not a string or number)";
      }
    }
    // A setting this backend does not take (a parameter file shared with the FPGA backend
    // names `device` for the CPU backend) is a warning; a bad value of one it takes refuses.
    IgnoredSettings ignored;
    const Status initialized = backend_->initialize(settings, &ignored);
    if (!ignored.empty()) {
      NODELET_WARN_THROTTLE(10.0, "matching backend '%s': %s", name.c_str(),
                            ignored.describe(*backend_).c_str());
    }
    if (!initialized.ok()) {
      NODELET_ERROR("matching backend '%s' refused its settings: %s. No disparity will be published.",
                    name.c_str(), initialized.message().c_str());
      backend_.reset();
      return;
    }
    NODELET_INFO("matching backend '%s' loaded: %s", name.c_str(), backend_->status().summary.c_str());
  } catch (const std::exception& e) {
    std::string known;
    if (loader_) {
      for (const std::string& declared : loader_->getDeclaredClasses()) known += " " + declared;
    }
    NODELET_ERROR("cannot load matching backend '%s' (parameter ~backend): %s. Known backends:%s. "
                  "No disparity will be published.",
                  name.c_str(), e.what(), known.empty() ? " none" : known.c_str());
    backend_.reset();
  }
}

void DisparityNodelet::connectCb() {
  std::lock_guard<std::mutex> lock(connect_mutex_);
  const bool wanted = disparity_pub_.getNumSubscribers() > 0 || matching_pub_.getNumSubscribers() > 0;
  if (!wanted || !backend_) {
    left_sub_.unsubscribe();
    left_info_sub_.unsubscribe();
    right_sub_.unsubscribe();
    right_info_sub_.unsubscribe();
    if (wanted) NODELET_ERROR("no matching backend loaded ('%s'): not subscribing", backend_name_.c_str());
  } else if (!left_sub_.getSubscriber()) {
    ros::NodeHandle& nh = getNodeHandle();
    // Raw transport hints: the images are matched, never shown.
    image_transport::TransportHints hints("raw", ros::TransportHints(), getPrivateNodeHandle());
    left_sub_.subscribe(*it_, "left/image_rect", 1, hints);
    left_info_sub_.subscribe(nh, "left/camera_info", 1);
    right_sub_.subscribe(*it_, "right/image_rect", 1, hints);
    right_info_sub_.subscribe(nh, "right/camera_info", 1);
  }
}

// The planes asked for by evidence_small_window / evidence_texture, and those the confidence
// checks configured in this nodelet's namespace need: pipeline.launch loads the same YAML
// (e.g. config/sparse.yaml with multi_window_check) into both nodelets, so a preset works
// without naming the evidence switches.
EvidenceRequest DisparityNodelet::evidenceRequest(const DisparityConfig& config) {
  EvidenceRequest request = toEvidenceRequest(config);
  bool multi_window = false, texture = false;
  getPrivateNodeHandle().param("multi_window_check", multi_window, false);
  getPrivateNodeHandle().param("texture_check", texture, false);
  request.small_window = request.small_window || multi_window;
  request.texture = request.texture || texture;
  return request;
}

void DisparityNodelet::configCb(DisparityConfig& config, uint32_t /*level*/) {
  MatcherOptions options;
  Status status = toMatcherOptions(config, &options);
  std::lock_guard<std::mutex> lock(backend_mutex_);  // also guards the config state below
  if (status) {
    if (backend_) status = backend_->configure(options, evidenceRequest(config));
  }
  const std::string refusal = config_guard_.update(&config, status, "matching parameters");
  if (!refusal.empty()) NODELET_ERROR_THROTTLE(1.0, "%s", refusal.c_str());
}

void DisparityNodelet::reject(const std::string& reason) {
  NODELET_ERROR_THROTTLE(2.0, "frame skipped: %s", reason.c_str());
  diagnostics_.rejected(reason);
}

Status DisparityNodelet::match(const Image& left, const CameraInfo& left_info, const Image& right,
                               const CameraInfo& right_info, Matching* into, StereoGeometry* geometry) {
  Status status = checkImageSize(left.width, left.height, max_image_pixels_, "left image");
  if (status) status = checkImageSize(right.width, right.height, max_image_pixels_, "right image");
  if (!status) return status;
  cv::Mat left_view, right_view;
  PixelEncoding left_encoding, right_encoding;
  status = viewImage(left, &left_view, &left_encoding);
  if (!status) return Status::Error("left " + status.message());
  status = viewImage(right, &right_view, &right_encoding);
  if (!status) return Status::Error("right " + status.message());
  status = stereoGeometryFromCameraInfo(left_info, right_info, left_view.size(), right_view.size(),
                                        geometry);
  if (!status) return status;
  // Views of the messages (mono) or of the conversion buffers (colour).
  cv::Mat left_grey, right_grey;
  status = toGrey(left_view, left_encoding, &left_grey_buffer_, &left_grey);
  if (status) status = toGrey(right_view, right_encoding, &right_grey_buffer_, &right_grey);
  if (!status) return status;
  if (left_grey.type() != right_grey.type()) {
    return Status::Error("left image is " + left.encoding + " but right image is " + right.encoding +
                         " (bit depths differ)");
  }
  matchIntoMessage(left_grey.rows, left_grey.cols, backend_->request(), into, &evidence_);
  return backend_->compute(left_grey, right_grey, &evidence_);
}

void DisparityNodelet::imageCb(const ImageConstPtr& left, const CameraInfoConstPtr& left_info,
                               const ImageConstPtr& right, const CameraInfoConstPtr& right_info) {
  const double stamp_difference = std::fabs((left->header.stamp - right->header.stamp).toSec());
  if (sync_tolerance_ >= 0.0 && stamp_difference > sync_tolerance_) {
    NODELET_WARN_THROTTLE(2.0, "pair dropped: left and right stamps differ by %.4f s > sync_tolerance %.4f s",
                          stamp_difference, sync_tolerance_);
    diagnostics_.rejected("stamps differ more than sync_tolerance");
    return;
  }
  std::lock_guard<std::mutex> lock(backend_mutex_);
  if (!backend_) return;
  if (!config_guard_.valid()) return reject("matching parameters invalid: " + config_guard_.error());
  const auto start = std::chrono::steady_clock::now();
  // (Unpublished when nobody subscribes to `matching`: the message then comes straight back.)
  const boost::shared_ptr<Matching> matching = matching_pool_.take();
  StereoGeometry geometry;
  Status status = match(*left, *left_info, *right, *right_info, matching.get(), &geometry);
  if (!status) {
    reject(status.message());
    return;
  }
  const float compute_ms =
      std::chrono::duration<float, std::milli>(std::chrono::steady_clock::now() - start).count();
  diagnostics_.computeTime(compute_ms);

  if (disparity_pub_.getNumSubscribers() > 0) {
    evidence_.toFloatDisparity(&float_disparity_);
    DisparityRange range{evidence_.min_disparity, evidence_.disparity_range, evidence_.subpixel};
    const boost::shared_ptr<stereo_msgs::DisparityImage> disparity = disparity_pool_.take();
    status = toDisparityImage(float_disparity_, geometry, range, left->header, disparity.get());
    if (!status) {
      reject(status.message());
      return;
    }
    disparity_pub_.publish(stereo_msgs::DisparityImageConstPtr(disparity));
  }
  if (matching_pub_.getNumSubscribers() > 0) {
    toMatchingMessage(evidence_, left->header, *left_info, *right_info, compute_ms, matching.get());
    matching_pub_.publish(MatchingConstPtr(matching));
  }
  diagnostics_.outputPublished();
}

}  // namespace embedded_stereo

PLUGINLIB_EXPORT_CLASS(embedded_stereo::DisparityNodelet, nodelet::Nodelet)
