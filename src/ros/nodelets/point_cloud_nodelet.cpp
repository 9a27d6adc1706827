// embedded_stereo/point_cloud: disparity + left/image_rect_color + left|right/camera_info ->
// points2 (organized PointCloud2 x, y, z, rgb) and depth/image_rect (REP 118) with
// depth/camera_info (the rectified left camera), through an image_transport camera publisher
// as openni2 and depth_image_proc lay out depth, so their consumers find the camera_info
// beside the image. With `target_frame`,
// points2 is transformed into that frame by tf2 (depth stays in the camera frame, as REP 118
// says); a cloud whose transform is not there yet waits at most `transform_timeout` seconds
// in a short queue served by a timer, so the callback never blocks on tf.
#include <chrono>
#include <deque>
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
#include <tf2_ros/buffer.h>
#include <tf2_ros/transform_listener.h>
#include <tf2_sensor_msgs/tf2_sensor_msgs.h>

#include "embedded_stereo/ros/depth_conversion.h"
#include "embedded_stereo/ros/disparity_image_conversion.h"
#include "embedded_stereo/ros/image_conversion.h"
#include "embedded_stereo/ros/message_pool.h"
#include "embedded_stereo/ros/point_cloud_conversion.h"
#include "embedded_stereo/ros/stereo_geometry.h"
#include "input_sync.h"
#include "output_queue.h"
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
  // Publishes `points` in target_frame_ if its transform is there; false if not (yet).
  bool publishTransformed(const sensor_msgs::PointCloud2ConstPtr& points, std::string* error);
  void pendingCb(const ros::WallTimerEvent&);

  std::unique_ptr<image_transport::ImageTransport> it_;
  message_filters::Subscriber<DisparityImage> disparity_sub_;
  image_transport::SubscriberFilter colour_sub_;
  message_filters::Subscriber<CameraInfo> left_info_sub_, right_info_sub_;
  InputSync<DisparityImage, Image, CameraInfo, CameraInfo> sync_;
  std::mutex connect_mutex_;
  ros::Publisher points_pub_;
  image_transport::CameraPublisher depth_pub_;
  DepthEncoding depth_encoding_ = DepthEncoding::kMetres32F;
  int64_t max_image_pixels_ = kDefaultMaxImagePixels;
  NodeletDiagnostics diagnostics_;

  // target_frame: tf2 and the clouds waiting for their transform.
  std::string target_frame_;
  double transform_timeout_ = 0.1;
  std::unique_ptr<tf2_ros::Buffer> tf_buffer_;
  std::unique_ptr<tf2_ros::TransformListener> tf_listener_;
  struct PendingCloud {
    sensor_msgs::PointCloud2ConstPtr points;
    ros::WallTime deadline;
  };
  static constexpr size_t kMaxPendingClouds = 8;
  // points2 and depth, written in place every frame (clouds waiting in pending_ are held).
  MessagePool<sensor_msgs::PointCloud2> points_pool_;
  MessagePool<Image> depth_pool_;
  std::mutex pending_mutex_;
  std::deque<PendingCloud> pending_;
  ros::WallTimer pending_timer_;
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
  private_nh.param("target_frame", target_frame_, std::string());
  private_nh.param("transform_timeout", transform_timeout_, 0.1);
  if (!(transform_timeout_ >= 0.0 && transform_timeout_ <= 10.0)) {
    NODELET_ERROR("transform_timeout %g refused: use 0..10 seconds; using 0.1", transform_timeout_);
    transform_timeout_ = 0.1;
  }
  if (!target_frame_.empty()) {
    tf_buffer_.reset(new tf2_ros::Buffer());
    tf_listener_.reset(new tf2_ros::TransformListener(*tf_buffer_, nh));  // its own thread
    pending_timer_ = nh.createWallTimer(ros::WallDuration(0.01), &PointCloudNodelet::pendingCb, this);
  }
  sync_.connect(approximate_sync, queue_size, disparity_sub_, colour_sub_, left_info_sub_,
                right_info_sub_, {"disparity", "left/image_rect_color", "left/camera_info", "right/camera_info"},
                boost::bind(&PointCloudNodelet::inputCb, this, _1, _2, _3, _4),
                [this](const std::string& warning) { NODELET_WARN("%s", warning.c_str()); });
  diagnostics_.init(nh, private_nh, getName());
  diagnostics_.setSyncSource([this] { return sync_.statistics(); });

  ros::SubscriberStatusCallback connect_cb = boost::bind(&PointCloudNodelet::connectCb, this);
  std::lock_guard<std::mutex> lock(connect_mutex_);
  points_pub_ = nh.advertise<sensor_msgs::PointCloud2>("points2", kOutputQueue, connect_cb, connect_cb);
  image_transport::SubscriberStatusCallback image_connect_cb = boost::bind(&PointCloudNodelet::connectCb, this);
  depth_pub_ = it_->advertiseCamera("depth/image_rect", 1, image_connect_cb, image_connect_cb, connect_cb,
                                    connect_cb);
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
  const boost::shared_ptr<sensor_msgs::PointCloud2> points = want_points ? points_pool_.take() : nullptr;
  const boost::shared_ptr<Image> depth = want_depth ? depth_pool_.take() : nullptr;
  auto depth_info = boost::make_shared<CameraInfo>();
  if (status && want_points) {
    status = toPointCloud(disparity_view, colour_view, colour_encoding, geometry, disparity->header,
                          points.get());
  }
  if (status && want_depth) {
    status = toDepthImage(disparity_view, geometry, depth_encoding_, disparity->header, depth.get());
    toDepthCameraInfo(*left_info, disparity->header, depth->width, depth->height, depth_info.get());
  }
  if (!status) {
    reject(status.message());
    return;
  }
  diagnostics_.computeTime(
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count());
  if (want_depth) depth_pub_.publish(depth, depth_info);
  if (want_points && !target_frame_.empty() && target_frame_ != points->header.frame_id) {
    std::string ignored;
    if (publishTransformed(points, &ignored)) {
      diagnostics_.outputPublished();
      return;
    }
    std::lock_guard<std::mutex> lock(pending_mutex_);
    if (pending_.size() >= kMaxPendingClouds) {
      reject("points2 of " + std::to_string(pending_.front().points->header.stamp.toSec()) +
             " dropped: more than " + std::to_string(kMaxPendingClouds) + " clouds wait for the transform to " +
             target_frame_);
      pending_.pop_front();
    }
    pending_.push_back({points, ros::WallTime::now() + ros::WallDuration(transform_timeout_)});
    return;
  }
  if (want_points) points_pub_.publish(points);
  diagnostics_.outputPublished();
}

bool PointCloudNodelet::publishTransformed(const sensor_msgs::PointCloud2ConstPtr& points, std::string* error) {
  try {  // no wait: a transform not there yet throws, and the cloud waits in pending_
    const geometry_msgs::TransformStamped transform =
        tf_buffer_->lookupTransform(target_frame_, points->header.frame_id, points->header.stamp);
    auto transformed = boost::make_shared<sensor_msgs::PointCloud2>();
    tf2::doTransform(*points, *transformed, transform);
    transformed->header.frame_id = target_frame_;
    points_pub_.publish(transformed);
    return true;
  } catch (const tf2::TransformException& e) {
    *error = e.what();
    return false;
  }
}

void PointCloudNodelet::pendingCb(const ros::WallTimerEvent&) {
  std::lock_guard<std::mutex> lock(pending_mutex_);
  while (!pending_.empty()) {
    PendingCloud& cloud = pending_.front();
    std::string error;
    if (publishTransformed(cloud.points, &error)) {
      diagnostics_.outputPublished();
    } else if (ros::WallTime::now() >= cloud.deadline) {
      reject("points2 not published: no transform from " + cloud.points->header.frame_id + " to " +
             target_frame_ + " at " + std::to_string(cloud.points->header.stamp.toSec()) + " within " +
             std::to_string(transform_timeout_) + " s" + (error.empty() ? "" : ": " + error));
    } else {
      return;  // the oldest still waits; the later ones wait behind it, in order
    }
    pending_.pop_front();
  }
}

}  // namespace embedded_stereo

PLUGINLIB_EXPORT_CLASS(embedded_stereo::PointCloudNodelet, nodelet::Nodelet)
