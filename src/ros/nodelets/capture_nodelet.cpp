// embedded_stereo/capture: a stereo source (two V4L2 devices, one side-by-side device, image
// files or a side-by-side video, the FPGA's cameras: src/capture/) to left|right/image_raw and
// left|right/camera_info, both views with the pair's stamp. Calibrations come from
// camera_info_manager (left|right_camera_info_url; the left/ and right/set_camera_info
// services ROS camera_calibration calls). Capture runs in its own thread while anyone
// subscribes to any of the four topics; a source that cannot be opened or stops delivering is
// reported (throttled error, diagnostics ERROR) and retried every retry_period seconds.
// A recording (image files, a video) plays its first pair only once the pipeline is
// connected: every capture topic has subscribers and their number has not changed for
// start_settle seconds (the lazily subscribing nodelets connect one after another, from the
// outputs back), so with loop off every pair reaches the outputs. Live cameras never wait.
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <memory>
#include <mutex>
#include <string>
#include <thread>

#include <boost/bind/bind.hpp>
#include <boost/make_shared.hpp>
#include <camera_info_manager/camera_info_manager.h>
#include <image_transport/image_transport.h>
#include <nodelet/nodelet.h>
#include <pluginlib/class_list_macros.hpp>
#include <sensor_msgs/CameraInfo.h>
#include <sensor_msgs/Image.h>

#include "capture_diagnostics.h"
#include "capture_parameters.h"
#include "embedded_stereo/capture/stereo_source_factory.h"
#include "embedded_stereo/ros/image_conversion.h"
#include "embedded_stereo/ros/message_pool.h"

namespace embedded_stereo {

class CaptureNodelet : public nodelet::Nodelet {
 public:
  ~CaptureNodelet() override;

 private:
  using State = CaptureDiagnostics::State;
  // One view: its publisher and calibration.
  struct Camera {
    std::string side, frame_id;
    image_transport::CameraPublisher publisher;
    std::unique_ptr<camera_info_manager::CameraInfoManager> info_manager;
    MessagePool<sensor_msgs::Image> image_pool;  // the frames, copied into reused messages
  };

  void onInit() override;
  // Subscriber (dis)connected on any topic: wakes the capture thread (never blocks).
  void connectCb();
  bool wanted() const;
  // The capture thread: open while wanted, grab, publish; close when nobody listens.
  void captureLoop();
  // Waits up to `seconds` or until stopped or woken by a (dis)connection.
  void pause(double seconds);
  // A recording's start: true once both views have subscribers whose numbers held still for
  // start_settle seconds; false if stopped or nobody wants the frames any more.
  bool waitForPipeline();
  void fail(const std::string& reason);
  void publish(const StereoFrame& frame);
  // The camera_info of `camera` for frames of `size` (an uncalibrated one of the frame's size
  // if the stored calibration is of another size, with a throttled error).
  sensor_msgs::CameraInfoPtr cameraInfo(Camera& camera, const cv::Mat& view, const std_msgs::Header& header);

  CaptureNodeletSettings settings_;
  std::unique_ptr<StereoSource> source_;  // used by the capture thread only
  std::unique_ptr<image_transport::ImageTransport> it_;
  Camera cameras_[2];
  CaptureDiagnostics diagnostics_;

  std::mutex wake_mutex_;  // guards woken_; with wake_ the capture thread's sleeps
  std::condition_variable wake_;
  bool woken_ = false;
  std::atomic<bool> stopping_{false};
  std::thread thread_;
};

CaptureNodelet::~CaptureNodelet() {
  stopping_ = true;
  {
    std::lock_guard<std::mutex> lock(wake_mutex_);
    woken_ = true;
  }
  wake_.notify_all();
  if (thread_.joinable()) thread_.join();  // at most one grab timeout
}

void CaptureNodelet::onInit() {
  ros::NodeHandle& nh = getNodeHandle();
  ros::NodeHandle& private_nh = getPrivateNodeHandle();
  settings_ = readCaptureSettings(private_nh);
  cameras_[0].side = "left";
  cameras_[0].frame_id = settings_.left_frame_id;
  cameras_[1].side = "right";
  cameras_[1].frame_id = settings_.right_frame_id;
  const std::string names[2] = {settings_.left_camera_name, settings_.right_camera_name};
  const std::string urls[2] = {settings_.left_camera_info_url, settings_.right_camera_info_url};
  for (int i = 0; i < 2; ++i) {
    // In <ns>/left and <ns>/right: the <ns>/left/set_camera_info service camera_calibration calls.
    ros::NodeHandle side_nh(nh, cameras_[i].side);
    cameras_[i].info_manager.reset(new camera_info_manager::CameraInfoManager(side_nh, names[i]));
    if (!urls[i].empty()) {
      if (!cameras_[i].info_manager->validateURL(urls[i])) {
        NODELET_ERROR("%s_camera_info_url '%s' is not a valid URL (file:///path.yaml, package://pkg/path.yaml)",
                      cameras_[i].side.c_str(), urls[i].c_str());
      } else {
        cameras_[i].info_manager->loadCameraInfo(urls[i]);
      }
    }
  }
  Status status = makeStereoSource(settings_.source, &source_);
  if (status && !(settings_.retry_period > 0)) {
    status = Status::Error("retry_period " + std::to_string(settings_.retry_period) + " must be > 0 (seconds)");
  }
  if (status && !(settings_.start_settle >= 0 && settings_.start_settle <= 60)) {
    status = Status::Error("start_settle " + std::to_string(settings_.start_settle) + " must be 0..60 (seconds)");
  }
  diagnostics_.init(nh, private_nh, getName(), source_ ? source_->describe() : settings_.source.source,
                    settings_.source.rate);
  it_.reset(new image_transport::ImageTransport(nh));
  image_transport::SubscriberStatusCallback image_cb = boost::bind(&CaptureNodelet::connectCb, this);
  ros::SubscriberStatusCallback info_cb = boost::bind(&CaptureNodelet::connectCb, this);
  for (Camera& camera : cameras_) {
    camera.publisher = it_->advertiseCamera(camera.side + "/image_raw", 1, image_cb, image_cb, info_cb, info_cb);
  }
  if (!status) {
    // Nothing to retry: the parameters are wrong. The topics and services stay up.
    NODELET_ERROR("capture: %s; nothing will be published", status.message().c_str());
    diagnostics_.setState(State::kError, status.message());
    source_.reset();
    return;
  }
  NODELET_INFO("capture: %s, starting when someone subscribes", source_->describe().c_str());
  thread_ = std::thread(&CaptureNodelet::captureLoop, this);
}

void CaptureNodelet::connectCb() {
  {
    std::lock_guard<std::mutex> lock(wake_mutex_);
    woken_ = true;
  }
  wake_.notify_all();
}

bool CaptureNodelet::wanted() const {
  for (const Camera& camera : cameras_) {
    if (camera.publisher.getNumSubscribers() > 0) return true;
  }
  return false;
}

void CaptureNodelet::pause(double seconds) {
  std::unique_lock<std::mutex> lock(wake_mutex_);
  wake_.wait_for(lock, std::chrono::duration<double>(seconds), [this] { return woken_ || stopping_; });
  woken_ = false;
}

bool CaptureNodelet::waitForPipeline() {
  using Clock = std::chrono::steady_clock;
  const auto settle = std::chrono::duration<double>(settings_.start_settle);
  uint32_t counts[2] = {0, 0};
  Clock::time_point since = Clock::now();
  bool logged = false;
  while (!stopping_ && wanted()) {
    const uint32_t now_counts[2] = {cameras_[0].publisher.getNumSubscribers(),
                                    cameras_[1].publisher.getNumSubscribers()};
    if (now_counts[0] != counts[0] || now_counts[1] != counts[1]) {
      counts[0] = now_counts[0];
      counts[1] = now_counts[1];
      since = Clock::now();
    } else if (counts[0] > 0 && counts[1] > 0 && Clock::now() - since >= settle) {
      return true;
    }
    if (!logged) {
      NODELET_INFO("capture: %s is a recording: its first pair waits until the pipeline is connected "
                   "(both views subscribed, unchanged for start_settle %.1f s)",
                   source_->describe().c_str(), settings_.start_settle);
      logged = true;
    }
    pause(0.05);
  }
  return false;
}

void CaptureNodelet::fail(const std::string& reason) {
  NODELET_ERROR_THROTTLE(5.0, "capture: %s; retrying every %.1f s", reason.c_str(), settings_.retry_period);
  diagnostics_.setState(State::kError, reason);
}

void CaptureNodelet::captureLoop() {
  const double timeout = effectiveGrabTimeout(settings_);
  bool open = false, finished = false;
  StereoFrame frame;  // its Mats are reused by the source
  while (!stopping_) {
    if (!wanted()) {
      if (open) source_->close();
      open = finished = false;
      diagnostics_.setState(State::kIdle);
      pause(1.0);
      continue;
    }
    if (finished) {  // played once (loop off): again when subscribers come anew
      pause(1.0);
      continue;
    }
    if (!open) {
      diagnostics_.setState(State::kOpening);
      if (source_->recorded() && !waitForPipeline()) continue;
      diagnostics_.openAttempt();
      const Status status = source_->open();
      if (!status) {
        fail(status.message());
        std::unique_lock<std::mutex> lock(wake_mutex_);  // retry_period, unless stopped
        wake_.wait_for(lock, std::chrono::duration<double>(settings_.retry_period), [this] { return bool(stopping_); });
        continue;
      }
      open = true;
      diagnostics_.setState(State::kStreaming);
      NODELET_INFO("capture: streaming from %s", source_->describe().c_str());
    }
    const Status status = source_->grab(timeout, &frame);
    if (!status) {
      source_->close();
      open = false;
      if (source_->finished()) {
        finished = true;
        diagnostics_.setState(State::kFinished);
        NODELET_INFO("capture: %s", status.message().c_str());
        continue;
      }
      fail(status.message());
      std::unique_lock<std::mutex> lock(wake_mutex_);
      wake_.wait_for(lock, std::chrono::duration<double>(settings_.retry_period), [this] { return bool(stopping_); });
      continue;
    }
    publish(frame);
    diagnostics_.setState(State::kStreaming);
    diagnostics_.published(source_->statistics());
    if (source_->finished()) {
      source_->close();
      open = false;
      finished = true;
      diagnostics_.setState(State::kFinished);
      NODELET_INFO("capture: %s played to its end (loop is off)", source_->describe().c_str());
    }
  }
  if (open) source_->close();
}

sensor_msgs::CameraInfoPtr CaptureNodelet::cameraInfo(Camera& camera, const cv::Mat& view,
                                                      const std_msgs::Header& header) {
  auto info = boost::make_shared<sensor_msgs::CameraInfo>(camera.info_manager->getCameraInfo());
  const bool calibrated = info->K[0] != 0.0;
  if (calibrated && (int(info->width) != view.cols || int(info->height) != view.rows)) {
    const std::string problem = camera.side + " camera_info is " + std::to_string(info->width) + "x" +
                                std::to_string(info->height) + " but the frames are " +
                                std::to_string(view.cols) + "x" + std::to_string(view.rows) +
                                ": publishing it uncalibrated (fix " + camera.side +
                                "_camera_info_url or calibrate again)";
    NODELET_ERROR_THROTTLE(5.0, "capture: %s", problem.c_str());
    diagnostics_.calibrationMismatch(problem);
    info.reset(new sensor_msgs::CameraInfo());
  }
  info->width = uint32_t(view.cols);
  info->height = uint32_t(view.rows);
  info->header = header;
  return info;
}

void CaptureNodelet::publish(const StereoFrame& frame) {
  ros::Time stamp;
  stamp.fromNSec(uint64_t(frame.stampNs()));
  const cv::Mat* views[2] = {&frame.left, &frame.right};
  for (int i = 0; i < 2; ++i) {
    Camera& camera = cameras_[i];
    std_msgs::Header header;
    header.stamp = stamp;
    header.frame_id = camera.frame_id;
    header.seq = uint32_t(frame.sequence);
    const boost::shared_ptr<sensor_msgs::Image> image = camera.image_pool.take();
    toImageMessage(*views[i], frame.encoding, header, image.get());  // one copy
    camera.publisher.publish(sensor_msgs::ImageConstPtr(image), cameraInfo(camera, *views[i], header));
  }
}

}  // namespace embedded_stereo

PLUGINLIB_EXPORT_CLASS(embedded_stereo::CaptureNodelet, nodelet::Nodelet)
