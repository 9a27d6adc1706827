// embedded_stereo/point_cloud: disparity + left/image_rect_color + left|right/camera_info ->
// points2 (organized PointCloud2 x, y, z, rgb) and depth (REP 118).
#include <chrono>
#include <memory>
#include <mutex>
#include <string>

#include <boost/bind/bind.hpp>
#include <image_transport/image_transport.h>
#include <image_transport/subscriber_filter.h>
#include <message_filters/subscriber.h>
#include <nodelet/nodelet.h>
#include <pluginlib/class_list_macros.hpp>
#include <sensor_msgs/CameraInfo.h>
#include <sensor_msgs/Image.h>
#include <sensor_msgs/PointCloud2.h>
#include <stereo_msgs/DisparityImage.h>

#include "embedded_stereo/ros/depth_conversion.h"
#include "embedded_stereo/ros/disparity_image_conversion.h"
#include "embedded_stereo/ros/image_conversion.h"
#include "embedded_stereo/ros/point_cloud_conversion.h"
#include "embedded_stereo/ros/stereo_geometry.h"
#include "input_sync.h"
#include "max_image_pixels.h"
#include "nodelet_diagnostics.h"

namespace embedded_stereo {

using namespace boost::placeholders;  // _1, _2, ... of boost::bind

using sensor_msgs::CameraInfo;
using sensor_msgs::CameraInfoConstPtr;
using sensor_msgs::Image;
using sensor_msgs::ImageConstPtr;
using stereo_msgs::DisparityImage;
using stereo_msgs::DisparityImageConstPtr;

class PointCloudNodelet : public nodelet::Nodelet {
 private:
  void onInit() override;
  void connectCb();
  void inputCb(const DisparityImageConstPtr& disparity, const ImageConstPtr& colour,
               const CameraInfoConstPtr& left_info, const CameraInfoConstPtr& right_info);
  void reject(const std::string& reason);

  std::unique_ptr<image_transport::ImageTransport> it_;
  message_filters::Subscriber<DisparityImage> disparity_sub_;
  image_transport::SubscriberFilter colour_sub_;
  message_filters::Subscriber<CameraInfo> left_info_sub_, right_info_sub_;
  InputSync<DisparityImage, Image, CameraInfo, CameraInfo> sync_;
  std::mutex connect_mutex_;
  ros::Publisher points_pub_, depth_pub_;
  DepthEncoding depth_encoding_ = DepthEncoding::kMetres32F;
  int64_t max_image_pixels_ = kDefaultMaxImagePixels;
  NodeletDiagnostics diagnostics_;
};

void PointCloudNodelet::onInit() {
  ros::NodeHandle& nh = getNodeHandle();
  ros::NodeHandle& private_nh = getPrivateNodeHandle();
  it_.reset(new image_transport::ImageTransport(nh));
  bool approximate_sync = false;
  int queue_size = 5;
  std::string depth_encoding;
  private_nh.param("approximate_sync", approximate_sync, false);
  private_nh.param("queue_size", queue_size, 5);
  private_nh.param("depth_encoding", depth_encoding, std::string("32FC1"));
  Status status = parseDepthEncoding(depth_encoding, &depth_encoding_);
  if (!status) {
    NODELET_ERROR("parameter depth_encoding refused: %s; publishing 32FC1", status.message().c_str());
    depth_encoding_ = DepthEncoding::kMetres32F;
  }
  if (queue_size < 1) {
    NODELET_ERROR("queue_size %d refused: must be >= 1; using 5", queue_size);
    queue_size = 5;
  }
  std::string error;
  max_image_pixels_ = readMaxImagePixels(private_nh, &error);
  if (!error.empty()) NODELET_ERROR("%s", error.c_str());
  sync_.connect(approximate_sync, queue_size, disparity_sub_, colour_sub_, left_info_sub_,
                right_info_sub_, {"disparity", "left/image_rect_color", "left/camera_info", "right/camera_info"},
                boost::bind(&PointCloudNodelet::inputCb, this, _1, _2, _3, _4),
                [this](const std::string& warning) { NODELET_WARN("%s", warning.c_str()); });
  diagnostics_.init(nh, private_nh, getName());
  diagnostics_.setSyncSource([this] { return sync_.statistics(); });

  ros::SubscriberStatusCallback connect_cb = boost::bind(&PointCloudNodelet::connectCb, this);
  std::lock_guard<std::mutex> lock(connect_mutex_);
  points_pub_ = nh.advertise<sensor_msgs::PointCloud2>("points2", 1, connect_cb, connect_cb);
  depth_pub_ = nh.advertise<Image>("depth", 1, connect_cb, connect_cb);
}

void PointCloudNodelet::connectCb() {
  std::lock_guard<std::mutex> lock(connect_mutex_);
  if (points_pub_.getNumSubscribers() == 0 && depth_pub_.getNumSubscribers() == 0) {
    disparity_sub_.unsubscribe();
    colour_sub_.unsubscribe();
    left_info_sub_.unsubscribe();
    right_info_sub_.unsubscribe();
  } else if (!disparity_sub_.getSubscriber()) {
    ros::NodeHandle& nh = getNodeHandle();
    image_transport::TransportHints hints("raw", ros::TransportHints(), getPrivateNodeHandle());
    disparity_sub_.subscribe(nh, "disparity", 1);
    colour_sub_.subscribe(*it_, "left/image_rect_color", 1, hints);
    left_info_sub_.subscribe(nh, "left/camera_info", 1);
    right_info_sub_.subscribe(nh, "right/camera_info", 1);
  }
}

void PointCloudNodelet::reject(const std::string& reason) {
  NODELET_ERROR_THROTTLE(2.0, "frame skipped: %s", reason.c_str());
  diagnostics_.rejected(reason);
}

void PointCloudNodelet::inputCb(const DisparityImageConstPtr& disparity, const ImageConstPtr& colour,
                                const CameraInfoConstPtr& left_info,
                                const CameraInfoConstPtr& right_info) {
  const auto start = std::chrono::steady_clock::now();
  cv::Mat disparity_view, colour_view;
  PixelEncoding colour_encoding;
  Status status = checkImageSize(disparity->image.width, disparity->image.height, max_image_pixels_,
                                 "disparity image");
  if (status) {
    status = checkImageSize(colour->width, colour->height, max_image_pixels_, "left/image_rect_color");
  }
  if (status) status = viewDisparityImage(*disparity, &disparity_view);
  if (status) {
    status = viewImage(*colour, &colour_view, &colour_encoding);
    if (!status) status = Status::Error("left/image_rect_color: " + status.message());
  }
  StereoGeometry geometry;
  if (status) {
    status = stereoGeometryFromCameraInfo(*left_info, *right_info, disparity_view.size(),
                                          disparity_view.size(), &geometry);
  }
  const bool want_points = points_pub_.getNumSubscribers() > 0;
  const bool want_depth = depth_pub_.getNumSubscribers() > 0;
  auto points = boost::make_shared<sensor_msgs::PointCloud2>();
  auto depth = boost::make_shared<Image>();
  if (status && want_points) {
    status = toPointCloud(disparity_view, colour_view, colour_encoding, geometry, disparity->header,
                          points.get());
  }
  if (status && want_depth) {
    status = toDepthImage(disparity_view, geometry, depth_encoding_, disparity->header, depth.get());
  }
  if (!status) {
    reject(status.message());
    return;
  }
  diagnostics_.computeTime(
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count());
  if (want_points) points_pub_.publish(points);
  if (want_depth) depth_pub_.publish(depth);
  diagnostics_.outputPublished();
}

}  // namespace embedded_stereo

PLUGINLIB_EXPORT_CLASS(embedded_stereo::PointCloudNodelet, nodelet::Nodelet)
