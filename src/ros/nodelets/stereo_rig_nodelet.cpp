// embedded_stereo/stereo_rig: the stereo rig's frames as tf2 static transforms, so that rviz
// shows both cameras and points2 can be transformed into the robot's frames:
//   [parent_frame ->] base_frame -> left optical frame -> right optical frame
// parent_frame -> base_frame: the rig's pose on the robot (parameters x, y, z in metres, roll,
// pitch, yaw in radians; only published when parent_frame is given); base_frame -> left
// optical: the REP 103 optical rotation (z forward, x right, y down, from a body frame with x
// forward, y left, z up); left -> right optical: the calibration's baseline along the
// rectified x axis, B = -P_right[3] / P_right[0], from left|right/camera_info. The optical
// frames' names are the camera_infos' frame_ids (the images carry the same ones). Republished
// when the baseline or a frame_id changes.
#include <cmath>
#include <memory>
#include <mutex>
#include <string>

#include <boost/bind/bind.hpp>
#include <geometry_msgs/TransformStamped.h>
#include <message_filters/subscriber.h>
#include <message_filters/sync_policies/approximate_time.h>
#include <message_filters/synchronizer.h>
#include <nodelet/nodelet.h>
#include <pluginlib/class_list_macros.hpp>
#include <sensor_msgs/CameraInfo.h>
#include <tf2/LinearMath/Quaternion.h>
#include <tf2_ros/static_transform_broadcaster.h>

#include "embedded_stereo/ros/stereo_geometry.h"

namespace embedded_stereo {

using namespace boost::placeholders;  // _1, _2 of boost::bind

using sensor_msgs::CameraInfo;
using sensor_msgs::CameraInfoConstPtr;

class StereoRigNodelet : public nodelet::Nodelet {
 private:
  using Policy = message_filters::sync_policies::ApproximateTime<CameraInfo, CameraInfo>;

  void onInit() override;
  void infoCb(const CameraInfoConstPtr& left, const CameraInfoConstPtr& right);

  std::string parent_frame_, base_frame_;
  double x_ = 0, y_ = 0, z_ = 0, roll_ = 0, pitch_ = 0, yaw_ = 0;
  message_filters::Subscriber<CameraInfo> left_sub_, right_sub_;
  std::unique_ptr<message_filters::Synchronizer<Policy>> sync_;
  std::unique_ptr<tf2_ros::StaticTransformBroadcaster> broadcaster_;
  std::mutex mutex_;
  double published_baseline_ = NAN;
  std::string published_left_, published_right_;
};

void StereoRigNodelet::onInit() {
  ros::NodeHandle& nh = getNodeHandle();
  ros::NodeHandle& private_nh = getPrivateNodeHandle();
  private_nh.param("parent_frame", parent_frame_, std::string());
  private_nh.param("base_frame", base_frame_, std::string("stereo_rig"));
  private_nh.param("x", x_, 0.0);
  private_nh.param("y", y_, 0.0);
  private_nh.param("z", z_, 0.0);
  private_nh.param("roll", roll_, 0.0);
  private_nh.param("pitch", pitch_, 0.0);
  private_nh.param("yaw", yaw_, 0.0);
  for (double v : {x_, y_, z_, roll_, pitch_, yaw_}) {
    if (!std::isfinite(v)) {
      NODELET_ERROR("the rig's pose (x, y, z, roll, pitch, yaw) must be finite; publishing it at the origin");
      x_ = y_ = z_ = roll_ = pitch_ = yaw_ = 0.0;
      break;
    }
  }
  if (base_frame_.empty()) {
    NODELET_ERROR("base_frame must not be empty; using stereo_rig");
    base_frame_ = "stereo_rig";
  }
  broadcaster_.reset(new tf2_ros::StaticTransformBroadcaster());
  left_sub_.subscribe(nh, "left/camera_info", 1);
  right_sub_.subscribe(nh, "right/camera_info", 1);
  sync_.reset(new message_filters::Synchronizer<Policy>(Policy(5), left_sub_, right_sub_));
  sync_->registerCallback(boost::bind(&StereoRigNodelet::infoCb, this, _1, _2));
}

void StereoRigNodelet::infoCb(const CameraInfoConstPtr& left, const CameraInfoConstPtr& right) {
  std::lock_guard<std::mutex> lock(mutex_);
  StereoGeometry geometry;
  const cv::Size left_size(static_cast<int>(left->width), static_cast<int>(left->height));
  const cv::Size right_size(static_cast<int>(right->width), static_cast<int>(right->height));
  const Status status = stereoGeometryFromCameraInfo(*left, *right, left_size, right_size, &geometry);
  if (!status) {
    NODELET_ERROR_THROTTLE(5.0, "rig transforms not published: %s", status.message().c_str());
    return;
  }
  if (left->header.frame_id.empty() || right->header.frame_id.empty()) {
    NODELET_ERROR_THROTTLE(5.0, "rig transforms not published: the camera_infos need frame_ids "
                                "(the optical frames' names)");
    return;
  }
  if (left->header.frame_id == right->header.frame_id) {
    NODELET_ERROR_THROTTLE(5.0, "rig transforms not published: both cameras have frame_id '%s'; "
                                "give each its own optical frame", left->header.frame_id.c_str());
    return;
  }
  if (std::abs(geometry.baseline - published_baseline_) < 1e-6 && left->header.frame_id == published_left_ &&
      right->header.frame_id == published_right_)
    return;

  std::vector<geometry_msgs::TransformStamped> transforms;
  const ros::Time stamp = left->header.stamp.isZero() ? ros::Time::now() : left->header.stamp;
  auto make = [&](const std::string& parent, const std::string& child, double tx, double ty, double tz,
                  const tf2::Quaternion& q) {
    geometry_msgs::TransformStamped t;
    t.header.stamp = stamp;
    t.header.frame_id = parent;
    t.child_frame_id = child;
    t.transform.translation.x = tx;
    t.transform.translation.y = ty;
    t.transform.translation.z = tz;
    t.transform.rotation.x = q.x();
    t.transform.rotation.y = q.y();
    t.transform.rotation.z = q.z();
    t.transform.rotation.w = q.w();
    transforms.push_back(t);
  };
  if (!parent_frame_.empty()) {
    tf2::Quaternion pose;
    pose.setRPY(roll_, pitch_, yaw_);
    make(parent_frame_, base_frame_, x_, y_, z_, pose);
  }
  tf2::Quaternion optical;
  optical.setRPY(-M_PI / 2, 0.0, -M_PI / 2);  // body (x fwd, y left, z up) -> optical (z fwd, x right, y down)
  make(base_frame_, left->header.frame_id, 0, 0, 0, optical);
  make(left->header.frame_id, right->header.frame_id, geometry.baseline, 0, 0, tf2::Quaternion(0, 0, 0, 1));
  broadcaster_->sendTransform(transforms);
  NODELET_INFO("rig transforms: %s%s -> %s -> %s (baseline %.4f)",
               parent_frame_.empty() ? "" : (parent_frame_ + " -> ").c_str(), base_frame_.c_str(),
               left->header.frame_id.c_str(), right->header.frame_id.c_str(), geometry.baseline);
  published_baseline_ = geometry.baseline;
  published_left_ = left->header.frame_id;
  published_right_ = right->header.frame_id;
}

}  // namespace embedded_stereo

PLUGINLIB_EXPORT_CLASS(embedded_stereo::StereoRigNodelet, nodelet::Nodelet)
