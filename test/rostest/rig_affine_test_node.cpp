// rostest node: affine rectification, its self-calibration and the rig in tf2, against a
// running pipeline (launch/pipeline.launch with rectify_mode affine, the correction of
// rig_affine_correction.yaml, the rig under base_link and points2 in base_link).
// The frames are the synthetic scene's (a parallel rig with exactly known depth) with the raw
// right image made misaligned by the inverse of the correction (roll, tx, ty), and a raw right
// camera_info that describes that misaligned camera. Checks:
//  - right/image_rect is, bit for bit, the core's AffineRectifier applied to the raw right
//    image; left/image_rect is the raw left image;
//  - right/camera_info_rect is consistent with the correction: the principal point the rig
//    truly has, the baseline of the raw right camera; so the disparity (bit-equal to the core's
//    on the published images) and depth match the scene's ground truth: depth stays metric;
//  - changing the correction through dynamic_reconfigure changes the next frame's right image;
//  - the service rectify/estimate_affine recovers the misalignment from the frames it saw;
//  - tf2: base_link -> stereo_rig -> left optical -> right optical as the parameters and the
//    baseline say, and points2 arrives in base_link, each point the camera-frame point moved
//    by that transform.
// Private parameters: namespace, manager, config, correction (the YAML the pipeline loaded),
// target_frame, rig pose (rig_x, rig_y, rig_z, rig_roll, rig_pitch, rig_yaw).
#include <gtest/gtest.h>
#include <ros/ros.h>

#include <cmath>
#include <memory>

#include <dynamic_reconfigure/Reconfigure.h>
#include <opencv2/imgproc.hpp>
#include <tf2/LinearMath/Transform.h>
#include <tf2_geometry_msgs/tf2_geometry_msgs.h>
#include <tf2_ros/buffer.h>
#include <tf2_ros/transform_listener.h>

#include "../support/synthetic_scene.h"
#include "embedded_stereo/EstimateAffine.h"
#include "embedded_stereo/core/rectification/affine_correction.h"
#include "embedded_stereo/core/rectification/affine_rectifier.h"
#include "embedded_stereo/tools/stereo_options.h"
#include "hardening_frames.h"
#include "hardening_harness.h"
#include "pipeline_reference.h"
#include "synthetic_output_checks.h"

namespace embedded_stereo {
namespace testing_support {
namespace {

struct RigSetup {
  std::string ns = "/stereo", manager = "stereo_nodelet_manager", config, correction_file,
              target_frame = "base_link";
  double rig[6] = {0, 0, 0, 0, 0, 0};  // x, y, z, roll, pitch, yaw of the rig in target_frame
  tools::StereoOptions options;
  AffineCorrection correction;
  SyntheticRig rig_geometry;
  SyntheticStereoPair truth;
  cv::Mat mask;
  Status loaded;
  bool connected = false;
  double next_stamp = 2000.0;
};

// The raw frame: the scene with the right view misaligned so that `correction` aligns it.
StereoFrameMessages misalignedFrame(const RigSetup& s, const AffineCorrection& correction) {
  StereoFrameMessages frame = goodFrame(s.rig_geometry, s.truth);
  const cv::Size size(s.rig_geometry.width, s.rig_geometry.height);
  const cv::Matx23d forward = affineForwardMatrix(correction, size);
  const cv::Matx23d inverse = affineInverseMatrix(correction, size);
  cv::Mat raw_right;  // raw(p) = true(forward(p)): the correction takes raw back to true
  cv::warpAffine(s.truth.right, raw_right, cv::Mat(forward), size, cv::INTER_LINEAR | cv::WARP_INVERSE_MAP,
                 cv::BORDER_REPLICATE);
  frame.right = toImage(raw_right, "rgb8", kHardeningRightFrame);
  // The raw right camera: its principal point where the true one came from.
  const double cx = s.rig_geometry.cx_right, cy = s.rig_geometry.cy;
  const double raw_cx = inverse(0, 0) * cx + inverse(0, 1) * cy + inverse(0, 2);
  const double raw_cy = inverse(1, 0) * cx + inverse(1, 1) * cy + inverse(1, 2);
  frame.right_info.K[2] = frame.right_info.P[2] = raw_cx;
  frame.right_info.K[5] = frame.right_info.P[6] = raw_cy;
  return frame;
}

class RigAffine : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    s_ = new RigSetup;
    ros::NodeHandle nh, pnh("~");
    pnh.param("namespace", s_->ns, s_->ns);
    pnh.param("manager", s_->manager, s_->manager);
    pnh.param("config", s_->config, s_->config);
    pnh.param("correction", s_->correction_file, s_->correction_file);
    pnh.param("target_frame", s_->target_frame, s_->target_frame);
    const char* keys[6] = {"rig_x", "rig_y", "rig_z", "rig_roll", "rig_pitch", "rig_yaw"};
    for (int i = 0; i < 6; ++i) pnh.param(keys[i], s_->rig[i], 0.0);
    s_->loaded = tools::loadOptionsYamlFile(s_->config, &s_->options);
    if (s_->loaded) s_->loaded = readAffineCorrection(s_->correction_file, &s_->correction);
    SyntheticSceneGeometry geometry;
    syntheticScenario("parallel", &s_->rig_geometry, &geometry);
    s_->truth = renderSyntheticScene(s_->rig_geometry, geometry);
    // Pixels near the image border may sample outside the raw image after the correction.
    cv::Mat mask = evaluationMask(s_->truth, s_->options.matcher.window_size, s_->options.matcher.min_disparity,
                                  s_->options.matcher.min_disparity + s_->options.matcher.disparity_range - 1);
    cv::Mat inner = cv::Mat::zeros(mask.size(), CV_8U);
    inner(cv::Rect(24, 24, mask.cols - 48, mask.rows - 48)).setTo(255);
    cv::bitwise_and(mask, inner, s_->mask);
    harness_ = new HardeningHarness(nh, s_->ns, s_->manager);
    using InfoCallback = boost::function<void(const sensor_msgs::CameraInfo::ConstPtr&)>;
    info_rect_ = nh.subscribe<sensor_msgs::CameraInfo>(
        s_->ns + "/right/camera_info_rect", 10, InfoCallback([](const sensor_msgs::CameraInfo::ConstPtr& m) {
          std::lock_guard<std::mutex> lock(info_mutex_);
          right_info_rect_[m->header.stamp.toNSec()] = *m;
        }));
    left_info_rect_sub_ = nh.subscribe<sensor_msgs::CameraInfo>(
        s_->ns + "/left/camera_info_rect", 10, InfoCallback([](const sensor_msgs::CameraInfo::ConstPtr& m) {
          std::lock_guard<std::mutex> lock(info_mutex_);
          left_info_rect_[m->header.stamp.toNSec()] = *m;
        }));
    tf_buffer_ = new tf2_ros::Buffer();
    tf_listener_ = new tf2_ros::TransformListener(*tf_buffer_);
    spinner_ = new ros::AsyncSpinner(2);
    spinner_->start();
    const ros::WallTime deadline = ros::WallTime::now() + ros::WallDuration(60.0);
    while (ros::ok() && !harness_->connected() && ros::WallTime::now() < deadline)
      ros::WallDuration(0.1).sleep();
    s_->connected = harness_->connected();
    ros::WallDuration(1.0).sleep();
  }

  static void TearDownTestSuite() {
    spinner_->stop();
    delete tf_listener_;
    delete tf_buffer_;
    delete spinner_;
    delete harness_;
    delete s_;
  }

  void SetUp() override {
    ASSERT_TRUE(s_->loaded.ok()) << s_->loaded.message();
    ASSERT_TRUE(s_->connected) << "within 60 s the pipeline did not connect to the raw topics";
  }

  static ros::Time nextStamp() {
    const ros::Time t(s_->next_stamp);
    s_->next_stamp += 1.0;
    return t;
  }

  static bool waitForInfos(const ros::Time& stamp, double timeout_s, sensor_msgs::CameraInfo* left,
                           sensor_msgs::CameraInfo* right) {
    const ros::WallTime deadline = ros::WallTime::now() + ros::WallDuration(timeout_s);
    while (ros::ok() && ros::WallTime::now() < deadline) {
      {
        std::lock_guard<std::mutex> lock(info_mutex_);
        const auto l = left_info_rect_.find(stamp.toNSec()), r = right_info_rect_.find(stamp.toNSec());
        if (l != left_info_rect_.end() && r != right_info_rect_.end()) {
          *left = l->second;
          *right = r->second;
          return true;
        }
      }
      ros::WallDuration(0.02).sleep();
    }
    return false;
  }

  // Publishes the frame misaligned by `correction` (the pipeline corrects by `applied`) and
  // checks what the file's header says.
  static void expectCorrected(const AffineCorrection& misalignment, const AffineCorrection& applied,
                              const std::string& what) {
    SCOPED_TRACE(what);
    const StereoFrameMessages frame = misalignedFrame(*s_, misalignment);
    const ros::Time stamp = nextStamp();
    harness_->publish(frame, stamp);
    ASSERT_TRUE(harness_->waitForOutputs(stamp, 30.0)) << "outputs did not arrive within 30 s";
    sensor_msgs::CameraInfo left_info, right_info;
    ASSERT_TRUE(waitForInfos(stamp, 5.0, &left_info, &right_info)) << "no camera_info_rect";

    // The images: the left one as it came, the right one the core's AffineRectifier's.
    const auto left = harness_->leftRect(stamp), right = harness_->rightRect(stamp);
    ASSERT_TRUE(left && right);
    cv::Mat raw_right_view, expected_right, expected_grey, buffer;
    PixelEncoding encoding;
    ASSERT_TRUE(viewImage(frame.right, &raw_right_view, &encoding).ok());
    AffineRectifier rectifier;
    ASSERT_TRUE(rectifier.configure(applied, raw_right_view.size()).ok());
    ASSERT_TRUE(rectifier.apply(raw_right_view, &expected_right).ok());
    ASSERT_TRUE(toGrey(expected_right, encoding, &buffer, &expected_grey).ok());
    cv::Mat published_right;
    PixelEncoding published_encoding;
    ASSERT_TRUE(viewImage(*right, &published_right, &published_encoding).ok());
    ASSERT_EQ(published_right.size(), expected_grey.size());
    EXPECT_EQ(cv::norm(published_right, expected_grey, cv::NORM_INF), 0.0)
        << "right/image_rect is not the core's AffineRectifier output";
    cv::Mat published_left, raw_left, left_grey, left_buffer;
    ASSERT_TRUE(viewImage(*left, &published_left, &published_encoding).ok());
    ASSERT_TRUE(viewImage(frame.left, &raw_left, &encoding).ok());
    ASSERT_TRUE(toGrey(raw_left, encoding, &left_buffer, &left_grey).ok());
    EXPECT_EQ(cv::norm(published_left, left_grey, cv::NORM_INF), 0.0) << "left/image_rect is not the raw left";

    // camera_info_rect: the true principal point and the raw baseline.
    EXPECT_NEAR(right_info.P[2], s_->rig_geometry.cx_right, 1e-6) << "right P[2]";
    EXPECT_NEAR(right_info.P[6], left_info.P[6], 1e-9) << "right P[6]";
    EXPECT_NEAR(-right_info.P[3] / right_info.P[0], s_->rig_geometry.baseline, 1e-9) << "baseline";

    // Disparity = the core's on the published images; depth and cloud metric.
    std::string problem;
    const stereo_msgs::DisparityImage expected =
        referenceDisparity(*left, *right, s_->options, left_info, right_info, stamp, &problem);
    ASSERT_EQ(problem, "");
    const auto disparity = harness_->disparity(stamp);
    EXPECT_EQ(compareDisparity(*disparity, expected), "") << "the disparity is not the core's";
    const DisparityFigures d = checkDisparity(*disparity, s_->truth, s_->mask, s_->rig_geometry, kHardeningLeftFrame);
    EXPECT_EQ(d.problem, "");
    EXPECT_GE(d.withinOne(), 0.9) << "mean |error| " << d.mean_abs_error;
    const DepthFigures z = checkDepth(*harness_->depth(stamp), *disparity, s_->truth, s_->mask, kHardeningLeftFrame);
    EXPECT_EQ(z.problem, "");
    EXPECT_LT(z.median_rel_error_vs_truth, 0.01) << "depth is not metric";

    // points2 in target_frame: moved back into the left optical frame, it is the scene.
    const auto points = harness_->points(stamp);
    ASSERT_TRUE(points);
    EXPECT_EQ(points->header.frame_id, s_->target_frame);
    geometry_msgs::TransformStamped to_target;
    ASSERT_NO_THROW(to_target = tf_buffer_->lookupTransform(s_->target_frame, kHardeningLeftFrame, ros::Time(0)));
    tf2::Transform t;
    tf2::fromMsg(to_target.transform, t);
    sensor_msgs::PointCloud2 in_camera = *points;
    const tf2::Transform back = t.inverse();
    for (size_t i = 0; i + in_camera.point_step <= in_camera.data.size(); i += in_camera.point_step) {
      float xyz[3];
      std::memcpy(xyz, &in_camera.data[i], sizeof xyz);  // x, y, z are the first three fields
      if (!std::isfinite(xyz[0])) continue;
      const tf2::Vector3 p = back * tf2::Vector3(xyz[0], xyz[1], xyz[2]);
      const float moved[3] = {float(p.x()), float(p.y()), float(p.z())};
      std::memcpy(&in_camera.data[i], moved, sizeof moved);
    }
    in_camera.header.frame_id = kHardeningLeftFrame;
    const CloudFigures c = checkCloud(in_camera, *disparity, s_->truth, s_->mask, s_->rig_geometry, kHardeningLeftFrame);
    EXPECT_EQ(c.problem, "");
    EXPECT_EQ(c.validity_mismatch, 0);
    EXPECT_EQ(c.bad_xy, 0);
    EXPECT_LT(c.median_rel_z_error, 0.01);
  }

  static bool setCorrection(const AffineCorrection& c) {
    dynamic_reconfigure::Reconfigure srv;
    const std::pair<const char*, double> values[] = {{"roll_degrees", c.roll_degrees}, {"tx", c.tx},
                                                     {"ty", c.ty}, {"scale", c.scale}};
    for (const auto& v : values) {
      dynamic_reconfigure::DoubleParameter p;
      p.name = v.first;
      p.value = v.second;
      srv.request.config.doubles.push_back(p);
    }
    const std::string service = s_->ns + "/rectify/set_parameters";
    return ros::service::waitForService(service, ros::Duration(10)) && ros::service::call(service, srv);
  }

  static RigSetup* s_;
  static HardeningHarness* harness_;
  static ros::AsyncSpinner* spinner_;
  static ros::Subscriber info_rect_, left_info_rect_sub_;
  static std::mutex info_mutex_;
  static std::map<uint64_t, sensor_msgs::CameraInfo> left_info_rect_, right_info_rect_;
  static tf2_ros::Buffer* tf_buffer_;
  static tf2_ros::TransformListener* tf_listener_;
};

RigSetup* RigAffine::s_ = nullptr;
HardeningHarness* RigAffine::harness_ = nullptr;
ros::AsyncSpinner* RigAffine::spinner_ = nullptr;
ros::Subscriber RigAffine::info_rect_, RigAffine::left_info_rect_sub_;
std::mutex RigAffine::info_mutex_;
std::map<uint64_t, sensor_msgs::CameraInfo> RigAffine::left_info_rect_, RigAffine::right_info_rect_;
tf2_ros::Buffer* RigAffine::tf_buffer_ = nullptr;
tf2_ros::TransformListener* RigAffine::tf_listener_ = nullptr;

TEST_F(RigAffine, a_correction_from_the_yaml_makes_the_misaligned_pair_metric) {
  expectCorrected(s_->correction, s_->correction, "the correction of the YAML");
  expectCorrected(s_->correction, s_->correction, "a second frame");
}

TEST_F(RigAffine, b_the_correction_changes_at_run_time) {
  AffineCorrection other = s_->correction;
  other.roll_degrees = -0.8;
  other.ty = -1.5;
  other.tx = 1.0;
  ASSERT_TRUE(setCorrection(other)) << "dynamic_reconfigure of rectify failed";
  ros::WallDuration(0.3).sleep();
  expectCorrected(other, other, "a correction set by dynamic_reconfigure");
  // An implausible one is refused and the previous one kept.
  AffineCorrection bad = other;
  bad.roll_degrees = 40.0;
  ASSERT_TRUE(setCorrection(bad));
  ros::WallDuration(0.3).sleep();
  expectCorrected(other, other, "after a refused correction (roll 40 degrees)");
  ASSERT_TRUE(setCorrection(s_->correction));
  ros::WallDuration(0.3).sleep();
}

TEST_F(RigAffine, c_the_service_estimates_the_misalignment_from_recent_frames) {
  // The nodelet keeps the last five pairs, one per second of stamps: five of the YAML's.
  for (int i = 0; i < 5; ++i) expectCorrected(s_->correction, s_->correction, "frame for the estimate");
  embedded_stereo::EstimateAffine srv;
  srv.request.apply = false;
  ASSERT_TRUE(ros::service::waitForService(s_->ns + "/rectify/estimate_affine", ros::Duration(10)));
  ASSERT_TRUE(ros::service::call(s_->ns + "/rectify/estimate_affine", srv));
  std::cout << srv.response.message << std::endl;
  ASSERT_TRUE(srv.response.success) << srv.response.message;
  EXPECT_NEAR(srv.response.roll_degrees, s_->correction.roll_degrees, 0.05);
  EXPECT_NEAR(srv.response.ty, s_->correction.ty, 0.2);
  EXPECT_LT(srv.response.after_median, 0.3);
  EXPECT_GT(srv.response.before_median, 1.0);
  EXPECT_TRUE(srv.response.sufficient) << srv.response.message;
}

TEST_F(RigAffine, d_the_rig_is_in_tf2) {
  geometry_msgs::TransformStamped left_to_right, target_to_left;
  ASSERT_TRUE(tf_buffer_->canTransform(kHardeningLeftFrame, kHardeningRightFrame, ros::Time(0), ros::Duration(10)));
  left_to_right = tf_buffer_->lookupTransform(kHardeningLeftFrame, kHardeningRightFrame, ros::Time(0));
  EXPECT_NEAR(left_to_right.transform.translation.x, s_->rig_geometry.baseline, 1e-9);
  EXPECT_NEAR(left_to_right.transform.translation.y, 0.0, 1e-9);
  EXPECT_NEAR(left_to_right.transform.rotation.w, 1.0, 1e-9);
  target_to_left = tf_buffer_->lookupTransform(s_->target_frame, kHardeningLeftFrame, ros::Time(0));
  // The optical axis (z of the optical frame) is the rig's x axis turned by roll, pitch, yaw.
  tf2::Transform t;
  tf2::fromMsg(target_to_left.transform, t);
  tf2::Quaternion pose;
  pose.setRPY(s_->rig[3], s_->rig[4], s_->rig[5]);
  const tf2::Vector3 axis = t.getBasis() * tf2::Vector3(0, 0, 1);
  const tf2::Vector3 expected_axis = tf2::Matrix3x3(pose) * tf2::Vector3(1, 0, 0);
  EXPECT_LT((axis - expected_axis).length(), 1e-9);
  const tf2::Vector3 right_of_image = t.getBasis() * tf2::Vector3(1, 0, 0);  // optical x = rig -y
  EXPECT_LT((right_of_image - tf2::Matrix3x3(pose) * tf2::Vector3(0, -1, 0)).length(), 1e-9);
  EXPECT_NEAR(t.getOrigin().x(), s_->rig[0], 1e-9);
  EXPECT_NEAR(t.getOrigin().z(), s_->rig[2], 1e-9);
}

}  // namespace
}  // namespace testing_support
}  // namespace embedded_stereo

int main(int argc, char** argv) {
  ::testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "rig_affine_test");
  ros::NodeHandle nh;
  return RUN_ALL_TESTS();
}
