// embedded_stereo/fpga_stereo: depth from the FPGA's own cameras, matched on the device where
// the camera interfaces wrote them (fpga::FpgaCameraStereo: the compact mode, nothing uploaded
// over the CPU bus, the confidence checks done on the device). It stands for capture, rectify,
// disparity and confidence_filter together when the cameras are wired to the FPGA: the
// capture source and the matcher are one device, so they agree on every pair.
//   disparity                          stereo_msgs/DisparityImage, the checked disparity (as
//                                      confidence_filter publishes it)
//   left|right/camera_info             every pair (camera_info_manager: left|right_camera_info_url)
//   left/image_rect, left/image_rect_color, right/image_rect
//                                      mono8, only while someone subscribes to them: then the
//                                      pair is read out over the bus too
// The cameras must need no rectification (a rig aligned as rectify mode none takes it; the
// device has no rectifier). The matching and confidence parameters are the disparity and
// confidence_filter nodelets', with dynamic_reconfigure servers of their own in the private
// namespaces `matching` and `confidence` (the launch file loads the flat YAML of
// config/default.yaml into both); only the checks the device runs are taken (left-right,
// uniqueness, cost thresholds: others are refused with the reason, as invalid values are), and a
// change reopens the device between two pairs. It runs while anyone subscribes to any
// of its topics; a device that cannot be opened is reported (throttled error, diagnostics) and
// retried every retry_period seconds. A device fault costs no pair (the CPU matches it, the
// diagnostics count it); a pair whose frame buffer was corrupted is reported and skipped.
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <memory>
#include <mutex>
#include <string>
#include <thread>

#include <boost/bind/bind.hpp>
#include <boost/make_shared.hpp>
#include <boost/thread/recursive_mutex.hpp>
#include <camera_info_manager/camera_info_manager.h>
#include <dynamic_reconfigure/server.h>
#include <image_transport/image_transport.h>
#include <nodelet/nodelet.h>
#include <pluginlib/class_list_macros.hpp>
#include <sensor_msgs/CameraInfo.h>
#include <sensor_msgs/Image.h>
#include <stereo_msgs/DisparityImage.h>

#include "embedded_stereo/ConfidenceFilterConfig.h"
#include "embedded_stereo/DisparityConfig.h"
#include "embedded_stereo/backends/fpga_backend.h"
#include "embedded_stereo/ros/config_conversion.h"
#include "embedded_stereo/ros/disparity_image_conversion.h"
#include "embedded_stereo/ros/image_conversion.h"
#include "embedded_stereo/ros/message_pool.h"
#include "embedded_stereo/ros/stereo_geometry.h"
#include "../../backends/fpga/fpga_camera_stereo.h"
#include "config_guard.h"
#include "nodelet_diagnostics.h"

namespace embedded_stereo {

using namespace boost::placeholders;  // _1, _2 of boost::bind

class FpgaStereoNodelet : public nodelet::Nodelet {
 public:
  ~FpgaStereoNodelet() override;

 private:
  struct Camera {
    std::string side, frame_id;
    ros::Publisher info;
    image_transport::Publisher image, colour;  // image_rect; image_rect_color (left only)
    std::unique_ptr<camera_info_manager::CameraInfoManager> info_manager;
    MessagePool<sensor_msgs::Image> image_pool;
  };

  void onInit() override;
  void matchingCb(DisparityConfig& config, uint32_t level);
  void confidenceCb(ConfidenceFilterConfig& config, uint32_t level);
  // The refusal rule of ConfigGuard for either set: accepted options go to `into` and the
  // device is reopened with them.
  template <typename Config, typename Options>
  void accept(Config* config, const Status& status, const std::string& what, ConfigGuard<Config>* guard,
              const Options& options, Options* into);
  void wake();
  bool wanted() const;
  bool imagesWanted() const;
  void pause(double seconds);
  void loop();
  void publish(const fpga::CameraStereoFrame& frame, const MatcherOptions& options);
  BackendStatus backendStatus() const;

  fpga::CameraStereoSettings settings_;
  // The parameters (options_mutex_): set by the dynamic_reconfigure callbacks, taken by the
  // loop thread when `reconfigured_`.
  std::mutex options_mutex_;
  MatcherOptions options_;
  ConfidenceOptions checks_;
  bool reconfigured_ = false;
  boost::recursive_mutex matching_config_mutex_, confidence_config_mutex_;
  std::unique_ptr<dynamic_reconfigure::Server<DisparityConfig>> matching_server_;
  std::unique_ptr<dynamic_reconfigure::Server<ConfidenceFilterConfig>> confidence_server_;
  ConfigGuard<DisparityConfig> matching_guard_;
  ConfigGuard<ConfidenceFilterConfig> confidence_guard_;
  double retry_period_ = 1.0;
  Camera cameras_[2];
  ros::Publisher disparity_pub_;
  std::unique_ptr<image_transport::ImageTransport> it_;
  MessagePool<stereo_msgs::DisparityImage> disparity_pool_;
  NodeletDiagnostics diagnostics_;

  fpga::FpgaCameraStereo stereo_;  // the loop thread's
  mutable std::mutex status_mutex_;
  bool open_ = false;
  std::string last_error_;
  fpga::CameraStereoCounters counters_;
  double modelled_fps_ = 0;

  std::mutex wake_mutex_;
  std::condition_variable wake_;
  bool woken_ = false;
  std::atomic<bool> stopping_{false};
  std::thread thread_;
};

FpgaStereoNodelet::~FpgaStereoNodelet() {
  stopping_ = true;
  wake();
  if (thread_.joinable()) thread_.join();
}

void FpgaStereoNodelet::onInit() {
  ros::NodeHandle& nh = getNodeHandle();
  ros::NodeHandle& private_nh = getPrivateNodeHandle();
  private_nh.param("fpga_device", settings_.device, std::string("model"));
  private_nh.param("width", settings_.width, 640);
  private_nh.param("height", settings_.height, 480);
  private_nh.param("device_timeout", settings_.device_timeout, 1.0);
  private_nh.param("verify_pixels", settings_.verify_pixels, settings_.verify_pixels);
  private_nh.param("retry_period", retry_period_, 1.0);
  if (!(retry_period_ > 0)) {
    NODELET_ERROR("retry_period %g refused: must be > 0 s; using 1", retry_period_);
    retry_period_ = 1.0;
  }
  const std::string sides[2] = {"left", "right"};
  std::string frame_ids[2], urls[2];
  private_nh.param("left_frame_id", frame_ids[0], std::string("left_camera_optical_frame"));
  private_nh.param("right_frame_id", frame_ids[1], std::string("right_camera_optical_frame"));
  private_nh.param("left_camera_info_url", urls[0], std::string());
  private_nh.param("right_camera_info_url", urls[1], std::string());
  it_.reset(new image_transport::ImageTransport(nh));
  image_transport::SubscriberStatusCallback image_cb = boost::bind(&FpgaStereoNodelet::wake, this);
  ros::SubscriberStatusCallback cb = boost::bind(&FpgaStereoNodelet::wake, this);
  for (int i = 0; i < 2; ++i) {
    Camera& c = cameras_[i];
    c.side = sides[i];
    c.frame_id = frame_ids[i];
    ros::NodeHandle side_nh(nh, c.side);
    c.info_manager.reset(new camera_info_manager::CameraInfoManager(side_nh, c.side));
    if (!urls[i].empty()) {
      if (c.info_manager->validateURL(urls[i])) {
        c.info_manager->loadCameraInfo(urls[i]);
      } else {
        NODELET_ERROR("%s_camera_info_url '%s' is not a valid URL", c.side.c_str(), urls[i].c_str());
      }
    }
    c.info = nh.advertise<sensor_msgs::CameraInfo>(c.side + "/camera_info", 1, cb, cb);
    c.image = it_->advertise(c.side + "/image_rect", 1, image_cb, image_cb);
    if (i == 0) c.colour = it_->advertise(c.side + "/image_rect_color", 1, image_cb, image_cb);
  }
  disparity_pub_ = nh.advertise<stereo_msgs::DisparityImage>("disparity", 1, cb, cb);
  diagnostics_.init(nh, private_nh, getName());
  diagnostics_.setBackendSource([this] { return backendStatus(); });
  // The parameters as the disparity and confidence_filter nodelets take them (their
  // descriptions give the defaults and the ranges); the servers call back at once with the
  // values in their namespaces.
  matching_server_.reset(new dynamic_reconfigure::Server<DisparityConfig>(matching_config_mutex_,
                                                                          ros::NodeHandle(private_nh, "matching")));
  matching_server_->setCallback(boost::bind(&FpgaStereoNodelet::matchingCb, this, _1, _2));
  confidence_server_.reset(new dynamic_reconfigure::Server<ConfidenceFilterConfig>(
      confidence_config_mutex_, ros::NodeHandle(private_nh, "confidence")));
  confidence_server_->setCallback(boost::bind(&FpgaStereoNodelet::confidenceCb, this, _1, _2));
  NODELET_INFO("fpga_stereo: the cameras of %s, %dx%d, matched on the device; starting when someone subscribes",
               settings_.device.c_str(), settings_.width, settings_.height);
  thread_ = std::thread(&FpgaStereoNodelet::loop, this);
}

void FpgaStereoNodelet::matchingCb(DisparityConfig& config, uint32_t /*level*/) {
  MatcherOptions options;
  const Status status = toMatcherOptions(config, &options);
  accept(&config, status, "matching parameters", &matching_guard_, options, &options_);
}

void FpgaStereoNodelet::confidenceCb(ConfidenceFilterConfig& config, uint32_t /*level*/) {
  ConfidenceOptions checks;
  Status status = toConfidenceOptions(config, &checks);
  if (status && !FpgaBackend::compactFits(checks)) {
    status = Status::Error("the device runs the left-right, uniqueness and cost threshold checks only (no texture, "
                           "second-best, multi-window or speckle check, no min_confidence, fill invalidate)");
  }
  accept(&config, status, "confidence parameters", &confidence_guard_, checks, &checks_);
}

template <typename Config, typename Options>
void FpgaStereoNodelet::accept(Config* config, const Status& status, const std::string& what,
                               ConfigGuard<Config>* guard, const Options& options, Options* into) {
  std::lock_guard<std::mutex> lock(options_mutex_);
  const std::string refused = guard->update(config, status, what);
  if (!refused.empty()) {
    NODELET_ERROR("fpga_stereo: %s", refused.c_str());
    return;
  }
  *into = options;
  reconfigured_ = true;
  wake();
}

void FpgaStereoNodelet::wake() {
  {
    std::lock_guard<std::mutex> lock(wake_mutex_);
    woken_ = true;
  }
  wake_.notify_all();
}

bool FpgaStereoNodelet::imagesWanted() const {
  return cameras_[0].image.getNumSubscribers() > 0 || cameras_[0].colour.getNumSubscribers() > 0 ||
         cameras_[1].image.getNumSubscribers() > 0;
}

bool FpgaStereoNodelet::wanted() const {
  return imagesWanted() || disparity_pub_.getNumSubscribers() > 0 || cameras_[0].info.getNumSubscribers() > 0 ||
         cameras_[1].info.getNumSubscribers() > 0;
}

void FpgaStereoNodelet::pause(double seconds) {
  std::unique_lock<std::mutex> lock(wake_mutex_);
  wake_.wait_for(lock, std::chrono::duration<double>(seconds), [this] { return woken_ || stopping_; });
  woken_ = false;
}

BackendStatus FpgaStereoNodelet::backendStatus() const {
  std::lock_guard<std::mutex> lock(status_mutex_);
  BackendStatus b;
  if (!open_) {
    b.level = BackendStatus::kError;
    b.summary = last_error_.empty() ? "not started (nobody subscribes)" : last_error_;
  } else if (counters_.pairs_fallback > 0 || counters_.pairs_lost > 0) {
    b.level = BackendStatus::kWarn;
    b.summary = "on the device " + settings_.device + "; faults: " + last_error_;
  } else {
    b.summary = "on the device " + settings_.device + " (cameras matched in place)";
  }
  auto add = [&b](const std::string& key, const std::string& value) { b.values.emplace_back(key, value); };
  add("device", settings_.device);
  add("pairs on the device", std::to_string(counters_.pairs_device));
  add("pairs on the fallback", std::to_string(counters_.pairs_fallback));
  add("pairs lost (frame buffer corrupted)", std::to_string(counters_.pairs_lost));
  add("pairs read out (images subscribed, or the fallback)", std::to_string(counters_.images_read));
  for (int k = 1; k < fpga::kDeviceFaultKinds; ++k) {
    add(std::string("faults: ") + fpga::toString(static_cast<fpga::DeviceFault>(k)), std::to_string(counters_.faults[k]));
  }
  char fps[32];
  std::snprintf(fps, sizeof(fps), "%.2f", modelled_fps_);
  add("modelled hardware frame rate (Hz)", fps);
  return b;
}

void FpgaStereoNodelet::loop() {
  bool open = false;
  fpga::CameraStereoFrame frame;
  MatcherOptions options;  // the ones the device runs with
  while (!stopping_) {
    bool valid;
    {
      // Nothing valid to run with (refused at start): wait for dynamic_reconfigure. New
      // parameters: opened again with them below, between two pairs.
      std::lock_guard<std::mutex> lock(options_mutex_);
      valid = matching_guard_.valid() && confidence_guard_.valid();
      if ((!valid || reconfigured_) && open) {
        stereo_.close();
        open = false;
      }
    }
    if (!valid) {
      pause(1.0);
      continue;
    }
    if (!wanted()) {
      if (open) stereo_.close();
      open = false;
      {
        std::lock_guard<std::mutex> lock(status_mutex_);
        open_ = false;
      }
      pause(1.0);
      continue;
    }
    if (!open) {
      ConfidenceOptions checks;
      {
        std::lock_guard<std::mutex> lock(options_mutex_);
        options = options_;
        checks = checks_;
        reconfigured_ = false;
      }
      const Status s = stereo_.open(settings_, options, checks);
      std::lock_guard<std::mutex> lock(status_mutex_);
      if (!s) {
        last_error_ = s.message();
        NODELET_ERROR_THROTTLE(5.0, "fpga_stereo: %s; retrying every %.1f s", s.message().c_str(), retry_period_);
      } else {
        open = open_ = true;
        NODELET_INFO("fpga_stereo: streaming from the cameras of %s", settings_.device.c_str());
      }
    }
    if (!open) {
      pause(retry_period_);
      continue;
    }
    const long lost = stereo_.counters().pairs_lost;
    const Status s = stereo_.next(std::max(1.0, 4.0 * settings_.device_timeout), imagesWanted(), &frame);
    {
      std::lock_guard<std::mutex> lock(status_mutex_);
      counters_ = stereo_.counters();
      modelled_fps_ = stereo_.modelledFrameRate();
      if (!s) last_error_ = s.message();
      else if (frame.producer.rfind("cpu", 0) == 0) last_error_ = frame.producer;
    }
    if (!s) {
      NODELET_ERROR_THROTTLE(5.0, "fpga_stereo: %s", s.message().c_str());
      if (stereo_.counters().pairs_lost > lost) continue;  // that pair only: the next one comes
      stereo_.close();  // the cameras or the device: opened again after retry_period
      open = false;
      pause(retry_period_);
      continue;
    }
    if (frame.producer.rfind("cpu", 0) == 0) NODELET_WARN_THROTTLE(5.0, "fpga_stereo: %s", frame.producer.c_str());
    publish(frame, options);
  }
  if (open) stereo_.close();
}

void FpgaStereoNodelet::publish(const fpga::CameraStereoFrame& frame, const MatcherOptions& options) {
  std_msgs::Header header;
  header.stamp.fromNSec(static_cast<uint64_t>(frame.pair.left_stamp_ns));
  header.seq = static_cast<uint32_t>(frame.pair.sequence);
  const cv::Size size(settings_.width, settings_.height);
  sensor_msgs::CameraInfoPtr infos[2];
  for (int i = 0; i < 2; ++i) {
    Camera& c = cameras_[i];
    header.frame_id = c.frame_id;
    infos[i] = boost::make_shared<sensor_msgs::CameraInfo>(c.info_manager->getCameraInfo());
    infos[i]->header = header;
    const cv::Mat& view = i == 0 ? frame.left : frame.right;
    if (frame.images && view.size() == size) {
      // The pair's images were read out (someone wanted them when it was matched, or for the
      // fallback): never an earlier pair's under this pair's stamp.
      if (c.image.getNumSubscribers() > 0) {
        const boost::shared_ptr<sensor_msgs::Image> image = c.image_pool.take();
        toImageMessage(view, "mono8", header, image.get());
        c.image.publish(sensor_msgs::ImageConstPtr(image));
      }
      if (i == 0 && c.colour.getNumSubscribers() > 0) {
        const boost::shared_ptr<sensor_msgs::Image> image = c.image_pool.take();
        toImageMessage(view, "mono8", header, image.get());
        c.colour.publish(sensor_msgs::ImageConstPtr(image));
      }
    }
    c.info.publish(sensor_msgs::CameraInfoConstPtr(infos[i]));
  }
  if (disparity_pub_.getNumSubscribers() == 0) return;
  StereoGeometry geometry;
  Status s = stereoGeometryFromCameraInfo(*infos[0], *infos[1], size, size, &geometry);
  if (!s) {
    NODELET_ERROR_THROTTLE(5.0, "fpga_stereo: no disparity without a rectified calibration of both cameras "
                                "(left|right_camera_info_url): %s", s.message().c_str());
    diagnostics_.rejected(s.message());
    return;
  }
  DisparityRange range;
  range.min_disparity = options.min_disparity;
  range.disparity_range = options.disparity_range;
  range.subpixel = options.subpixel != Subpixel::kOff;
  header.frame_id = cameras_[0].frame_id;
  const boost::shared_ptr<stereo_msgs::DisparityImage> message = disparity_pool_.take();
  s = toDisparityImage(frame.disparity, geometry, range, header, message.get());
  if (!s) {
    NODELET_ERROR_THROTTLE(5.0, "fpga_stereo: %s", s.message().c_str());
    diagnostics_.rejected(s.message());
    return;
  }
  disparity_pub_.publish(stereo_msgs::DisparityImageConstPtr(message));
  diagnostics_.outputPublished();
}

}  // namespace embedded_stereo

PLUGINLIB_EXPORT_CLASS(embedded_stereo::FpgaStereoNodelet, nodelet::Nodelet)
