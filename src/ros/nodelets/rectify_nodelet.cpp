// embedded_stereo/rectify: left|right/image_raw (+ camera_info) -> left|right/image_rect (mono8)
// and left|right/image_rect_color. Mode `none`: already rectified input passed through without
// copying; mode `calibrated`: undistort and rectify from the camera_info (as image_proc).
#include <array>
#include <chrono>
#include <memory>
#include <mutex>
#include <string>

#include <cv_bridge/cv_bridge.h>
#include <image_geometry/pinhole_camera_model.h>
#include <boost/bind/bind.hpp>
#include <image_transport/image_transport.h>
#include <nodelet/nodelet.h>
#include <opencv2/imgproc.hpp>
#include <pluginlib/class_list_macros.hpp>
#include <sensor_msgs/CameraInfo.h>
#include <sensor_msgs/Image.h>

#include "embedded_stereo/ros/image_conversion.h"
#include "embedded_stereo/ros/stereo_geometry.h"
#include "max_image_pixels.h"
#include "nodelet_diagnostics.h"

namespace embedded_stereo {

using namespace boost::placeholders;  // _1, _2, ... of boost::bind

using sensor_msgs::CameraInfoConstPtr;
using sensor_msgs::Image;
using sensor_msgs::ImageConstPtr;

class RectifyNodelet : public nodelet::Nodelet {
 private:
  enum class Mode { kNone, kCalibrated };
  // One camera: its subscriptions, publishers and camera model.
  struct Camera {
    std::string side;  // "left" or "right"
    image_transport::Subscriber image_sub;         // mode none
    image_transport::CameraSubscriber camera_sub;  // mode calibrated
    image_transport::Publisher rect_pub, colour_pub;
    image_geometry::PinholeCameraModel model;
    cv::Mat grey_buffer;  // colour -> grey conversion, reused; never a view of a message
  };

  void onInit() override;
  void connectCb();
  void passThrough(Camera& camera, const ImageConstPtr& image);
  void rectify(Camera& camera, const ImageConstPtr& image, const CameraInfoConstPtr& info);
  // Publishes `colour` (any accepted encoding) on image_rect_color and its mono8 on image_rect.
  Status publish(Camera& camera, const ImageConstPtr& colour);
  void reject(const Camera& camera, const std::string& reason);

  Mode mode_ = Mode::kNone;
  int interpolation_ = cv::INTER_LINEAR;
  int64_t max_image_pixels_ = kDefaultMaxImagePixels;
  std::unique_ptr<image_transport::ImageTransport> it_;
  std::array<Camera, 2> cameras_;
  std::mutex connect_mutex_;
  std::mutex process_mutex_;
  NodeletDiagnostics diagnostics_;
};

void RectifyNodelet::onInit() {
  ros::NodeHandle& nh = getNodeHandle();
  ros::NodeHandle& private_nh = getPrivateNodeHandle();
  it_.reset(new image_transport::ImageTransport(nh));
  std::string mode;
  private_nh.param("mode", mode, std::string("none"));
  private_nh.param("interpolation", interpolation_, static_cast<int>(cv::INTER_LINEAR));
  if (mode == "calibrated") {
    mode_ = Mode::kCalibrated;
  } else if (mode != "none") {
    NODELET_ERROR("parameter mode '%s' refused: use none or calibrated; nothing will be published",
                  mode.c_str());
    return;
  }
  if (interpolation_ < cv::INTER_NEAREST || interpolation_ > cv::INTER_LANCZOS4) {
    NODELET_ERROR("parameter interpolation %d refused: use 0 (nearest) .. 4 (lanczos); using 1 (linear)",
                  interpolation_);
    interpolation_ = cv::INTER_LINEAR;
  }
  std::string error;
  max_image_pixels_ = readMaxImagePixels(private_nh, &error);
  if (!error.empty()) NODELET_ERROR("%s", error.c_str());
  diagnostics_.init(nh, private_nh, getName());
  cameras_[0].side = "left";
  cameras_[1].side = "right";
  image_transport::SubscriberStatusCallback connect_cb = boost::bind(&RectifyNodelet::connectCb, this);
  std::lock_guard<std::mutex> lock(connect_mutex_);
  for (Camera& camera : cameras_) {
    camera.rect_pub = it_->advertise(camera.side + "/image_rect", 1, connect_cb, connect_cb);
    camera.colour_pub = it_->advertise(camera.side + "/image_rect_color", 1, connect_cb, connect_cb);
  }
}

void RectifyNodelet::connectCb() {
  std::lock_guard<std::mutex> lock(connect_mutex_);
  for (Camera& camera : cameras_) {
    const bool wanted =
        camera.rect_pub.getNumSubscribers() > 0 || camera.colour_pub.getNumSubscribers() > 0;
    if (!wanted) {
      camera.image_sub.shutdown();
      camera.camera_sub.shutdown();
      continue;
    }
    image_transport::TransportHints hints("raw", ros::TransportHints(), getPrivateNodeHandle());
    const std::string topic = camera.side + "/image_raw";
    if (mode_ == Mode::kNone && !camera.image_sub) {
      camera.image_sub = it_->subscribe(
          topic, 1, boost::bind(&RectifyNodelet::passThrough, this, boost::ref(camera), _1),
          ros::VoidPtr(), hints);
    } else if (mode_ == Mode::kCalibrated && !camera.camera_sub) {
      camera.camera_sub = it_->subscribeCamera(
          topic, 1, boost::bind(&RectifyNodelet::rectify, this, boost::ref(camera), _1, _2),
          ros::VoidPtr(), hints);
    }
  }
}

void RectifyNodelet::reject(const Camera& camera, const std::string& reason) {
  NODELET_ERROR_THROTTLE(2.0, "%s frame skipped: %s", camera.side.c_str(), reason.c_str());
  diagnostics_.rejected(camera.side + ": " + reason);
}

Status RectifyNodelet::publish(Camera& camera, const ImageConstPtr& colour) {
  cv::Mat view;
  PixelEncoding encoding;
  Status status = viewImage(*colour, &view, &encoding);
  if (!status) return status;
  if (camera.colour_pub.getNumSubscribers() > 0) camera.colour_pub.publish(colour);
  if (camera.rect_pub.getNumSubscribers() > 0) {
    if (encoding == PixelEncoding::kMono8) {
      camera.rect_pub.publish(colour);  // same message, no copy
    } else {
      cv::Mat grey;
      status = toGrey(view, encoding, &camera.grey_buffer, &grey);
      if (!status) return status;
      cv_bridge::CvImage mono(colour->header, "mono8");
      if (grey.depth() == CV_16U) {
        grey.convertTo(mono.image, CV_8U, 1.0 / 256.0);
      } else {
        mono.image = grey;  // toImageMsg() below copies it
      }
      camera.rect_pub.publish(mono.toImageMsg());
    }
  }
  if (camera.side == "left") diagnostics_.outputPublished();  // the rate of pairs
  return Status::Ok();
}

void RectifyNodelet::passThrough(Camera& camera, const ImageConstPtr& image) {
  std::lock_guard<std::mutex> lock(process_mutex_);
  const auto start = std::chrono::steady_clock::now();
  Status status = checkImageSize(image->width, image->height, max_image_pixels_, "image");
  if (status) status = publish(camera, image);
  if (!status) return reject(camera, status.message());
  diagnostics_.computeTime(
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count());
}

void RectifyNodelet::rectify(Camera& camera, const ImageConstPtr& image,
                             const CameraInfoConstPtr& info) {
  std::lock_guard<std::mutex> lock(process_mutex_);
  const auto start = std::chrono::steady_clock::now();
  cv::Mat raw;
  PixelEncoding encoding;
  Status status = checkImageSize(image->width, image->height, max_image_pixels_, "image");
  if (status) status = viewImage(*image, &raw, &encoding);
  // K, D, R and P: finite, plausible, and a sane mapping (no garbage from NaN or huge D).
  if (status) status = checkRectificationCalibration(*info, raw.size(), camera.side);
  if (!status) return reject(camera, status.message());
  auto rectified = boost::make_shared<cv_bridge::CvImage>(image->header, image->encoding);
  try {
    camera.model.fromCameraInfo(*info);
    camera.model.rectifyImage(raw, rectified->image, interpolation_);
  } catch (const std::exception& e) {  // image_geometry::Exception, cv::Exception
    return reject(camera, std::string("rectification failed: ") + e.what());
  }
  status = publish(camera, rectified->toImageMsg());
  if (!status) return reject(camera, status.message());
  diagnostics_.computeTime(
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count());
}

}  // namespace embedded_stereo

PLUGINLIB_EXPORT_CLASS(embedded_stereo::RectifyNodelet, nodelet::Nodelet)
