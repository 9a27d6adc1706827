// rostest node for the capture nodelet with the `files` source through the whole pipeline
// (capture -> rectify none -> disparity -> confidence_filter -> point_cloud).
//
// `capture_pipeline_test_node --prepare DIR` (run by the .test file's <param command>, before
// any node starts) writes the data into DIR: `pairs` pairs of the Aloe scene from Debian's
// opencv-doc at half size (left%04d.png, right%04d.png, each with its index marked in the
// top-left block), the same pairs as a side-by-side MJPEG AVI (sbs.avi), and calibration
// YAMLs left.yaml / right.yaml (f 500 px, principal point at the centre, 0.1 m baseline).
//
// The test then checks, from the first pair that made it through the chain (earlier ones are
// lost while the lazily subscribing nodelets connect), that `check_pairs` consecutive captured
// pairs each give a disparity and a points2 with the capture stamp; left and right share the
// stamp; the images hold the files' content in order (loop on); the camera_info carries the
// URL's calibration; and (set_camera_info true) that left/set_camera_info stores a new
// calibration in the URL's file and the next camera_info carries it. DIR is removed at the end.
#include <gtest/gtest.h>
#include <ros/ros.h>

#include <cstdio>
#include <map>
#include <mutex>
#include <set>
#include <string>
#include <vector>

#include <diagnostic_msgs/DiagnosticArray.h>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>
#include <sensor_msgs/CameraInfo.h>
#include <sensor_msgs/Image.h>
#include <sensor_msgs/PointCloud2.h>
#include <sensor_msgs/SetCameraInfo.h>
#include <stereo_msgs/DisparityImage.h>

#include "embedded_stereo/ros/image_conversion.h"
#include "embedded_stereo/tools/camera_info_yaml.h"

namespace embedded_stereo {
namespace {

constexpr int kWidth = 640, kHeight = 552, kMarkSize = 16;
constexpr double kFocal = 500.0, kBaseline = 0.1;
const char* const kAloe = "/usr/share/doc/opencv-doc/examples/data/aloe";

int markOf(int index) { return 30 + 40 * index; }

// The index marked in an image (nearest mark), -1 if none is near.
int readIndex(const cv::Mat& image, int pairs) {
  const double value = cv::mean(image(cv::Rect(3, 3, kMarkSize - 6, kMarkSize - 6)))[0];
  for (int i = 0; i < pairs; ++i) {
    if (std::abs(value - markOf(i)) < 8) return i;
  }
  return -1;
}

cv::Mat preparedView(const std::string& side, int index) {
  cv::Mat full = cv::imread(std::string(kAloe) + (side == "left" ? "L.jpg" : "R.jpg"), cv::IMREAD_COLOR);
  if (full.empty()) return full;
  cv::Mat half;
  cv::resize(full, half, cv::Size(), 0.5, 0.5, cv::INTER_AREA);
  cv::Mat view = half(cv::Rect(0, 0, kWidth, kHeight)).clone();
  view(cv::Rect(0, 0, kMarkSize, kMarkSize)).setTo(cv::Scalar::all(markOf(index)));
  return view;
}

int prepare(const std::string& dir, int pairs) {
  if (std::system(("mkdir -p '" + dir + "'").c_str()) != 0) return 1;
  cv::VideoWriter video(dir + "/sbs.avi", cv::CAP_OPENCV_MJPEG, cv::VideoWriter::fourcc('M', 'J', 'P', 'G'),
                        10.0, cv::Size(2 * kWidth, kHeight));
  if (!video.isOpened()) return 1;
  char name[64];
  for (int i = 0; i < pairs; ++i) {
    const cv::Mat left = preparedView("left", i), right = preparedView("right", i);
    if (left.empty() || right.empty()) return 1;
    std::snprintf(name, sizeof(name), "/left%04d.png", i);
    if (!cv::imwrite(dir + name, left)) return 1;
    std::snprintf(name, sizeof(name), "/right%04d.png", i);
    if (!cv::imwrite(dir + name, right)) return 1;
    cv::Mat both;
    cv::hconcat(left, right, both);
    video.write(both);
  }
  const double cx = (kWidth - 1) / 2.0, cy = (kHeight - 1) / 2.0;
  if (!tools::saveCameraInfoYaml(dir + "/left.yaml", tools::makeRectifiedCameraInfo(kWidth, kHeight, kFocal, cx, cy, 0.0), "left") ||
      !tools::saveCameraInfoYaml(dir + "/right.yaml", tools::makeRectifiedCameraInfo(kWidth, kHeight, kFocal, cx, cy, kBaseline), "right")) {
    return 1;
  }
  std::printf("%s", dir.c_str());  // the value of the <param command>
  return 0;
}

// What arrives, by stamp.
struct Recorder {
  std::mutex mutex;
  std::vector<ros::Time> left_stamps;  // in arrival order
  std::vector<int> left_indices;       // the marked index of each left image
  std::set<ros::Time> right_stamps, disparity_stamps, points_stamps;
  std::map<ros::Time, sensor_msgs::CameraInfo> left_infos, right_infos;
  std::vector<std::string> content_problems;
  std::string diagnostics_summary;
  unsigned diagnostics_level = 255;
};

class CapturePipeline : public ::testing::Test {
 protected:
  void SetUp() override {
    ros::NodeHandle pnh("~");
    pnh.param("namespace", ns_, ns_);
    pnh.param("mode", mode_, mode_);
    pnh.param("dir", dir_, dir_);
    pnh.param("pairs", pairs_, pairs_);
    pnh.param("check_pairs", check_pairs_, check_pairs_);
    pnh.param("set_camera_info", set_camera_info_, set_camera_info_);
    pnh.param("timeout", timeout_, timeout_);
    for (int i = 0; i < pairs_; ++i) expected_left_.push_back(preparedView("left", i));
  }

  void leftImage(const sensor_msgs::ImageConstPtr& msg) {
    cv::Mat view;
    PixelEncoding encoding;
    std::string problem;
    const Status status = viewImage(*msg, &view, &encoding);
    int index = -1;
    if (!status || msg->encoding != "bgr8") {
      problem = "left image: " + status.message() + " encoding " + msg->encoding;
    } else {
      index = readIndex(view, pairs_);
      if (index < 0) {
        problem = "left image carries no index mark";
      } else if (view.size() != expected_left_[index].size()) {
        problem = "left image of another size";
      } else {
        cv::Mat diff;
        cv::absdiff(view, expected_left_[index], diff);
        const cv::Scalar m = cv::mean(diff);
        const double mean = (m[0] + m[1] + m[2]) / 3;
        // PNG: exact; the MJPEG video within JPEG tolerance.
        if (mode_ == "sequence" ? cv::norm(view, expected_left_[index], cv::NORM_INF) != 0 : mean > 8.0) {
          problem = "left image " + std::to_string(index) + " differs from the file (mean " + std::to_string(mean) + ")";
        }
      }
    }
    std::lock_guard<std::mutex> lock(rec_.mutex);
    rec_.left_stamps.push_back(msg->header.stamp);
    rec_.left_indices.push_back(index);
    if (msg->header.frame_id != "left_camera_optical_frame") problem += " frame_id " + msg->header.frame_id;
    if (!problem.empty()) rec_.content_problems.push_back(problem);
  }

  bool waitFor(const std::function<bool()>& done, double seconds) {
    const ros::WallTime end = ros::WallTime::now() + ros::WallDuration(seconds);
    while (ros::ok() && ros::WallTime::now() < end) {
      {
        std::lock_guard<std::mutex> lock(rec_.mutex);
        if (done()) return true;
      }
      ros::WallDuration(0.02).sleep();
    }
    std::lock_guard<std::mutex> lock(rec_.mutex);
    return done();
  }

  std::string ns_ = "/stereo", mode_ = "sequence", dir_;
  int pairs_ = 4, check_pairs_ = 5;
  bool set_camera_info_ = false;
  double timeout_ = 60.0;
  std::vector<cv::Mat> expected_left_;
  Recorder rec_;
};

TEST_F(CapturePipeline, EveryPairThroughThePipelineWithTheCaptureStamp) {
  if (mode_ == "failure") GTEST_SKIP() << "no pairs in mode failure";
  ASSERT_FALSE(expected_left_.empty() || expected_left_[0].empty()) << "Debian's opencv-doc Aloe pair is missing";
  ros::NodeHandle nh(ns_);
  ros::AsyncSpinner spinner(3);
  spinner.start();
  ros::Subscriber subs[] = {
      nh.subscribe<sensor_msgs::Image>("left/image_raw", 20, [this](const sensor_msgs::ImageConstPtr& m) { leftImage(m); }),
      nh.subscribe<sensor_msgs::Image>("right/image_raw", 20, [this](const sensor_msgs::ImageConstPtr& m) {
        std::lock_guard<std::mutex> lock(rec_.mutex);
        rec_.right_stamps.insert(m->header.stamp);
      }),
      nh.subscribe<sensor_msgs::CameraInfo>("left/camera_info", 20, [this](const sensor_msgs::CameraInfoConstPtr& m) {
        std::lock_guard<std::mutex> lock(rec_.mutex);
        rec_.left_infos[m->header.stamp] = *m;
      }),
      nh.subscribe<sensor_msgs::CameraInfo>("right/camera_info", 20, [this](const sensor_msgs::CameraInfoConstPtr& m) {
        std::lock_guard<std::mutex> lock(rec_.mutex);
        rec_.right_infos[m->header.stamp] = *m;
      }),
      nh.subscribe<stereo_msgs::DisparityImage>("disparity", 20, [this](const stereo_msgs::DisparityImageConstPtr& m) {
        std::lock_guard<std::mutex> lock(rec_.mutex);
        rec_.disparity_stamps.insert(m->header.stamp);
      }),
      nh.subscribe<sensor_msgs::PointCloud2>("points2", 20, [this](const sensor_msgs::PointCloud2ConstPtr& m) {
        std::lock_guard<std::mutex> lock(rec_.mutex);
        rec_.points_stamps.insert(m->header.stamp);
      })};
  (void)subs;

  // The first captured pair with a disparity: from there on every pair must come through.
  ros::Time first;
  ASSERT_TRUE(waitFor([&] {
    if (rec_.disparity_stamps.empty()) return false;
    first = *rec_.disparity_stamps.begin();
    return true;
  }, timeout_)) << "no disparity within " << timeout_ << " s (" << rec_.left_stamps.size() << " pairs captured)";
  std::vector<ros::Time> checked;
  ASSERT_TRUE(waitFor([&] {
    checked.clear();
    for (const ros::Time& t : rec_.left_stamps) {
      if (t >= first && int(checked.size()) < check_pairs_) checked.push_back(t);
    }
    if (int(checked.size()) < check_pairs_) return false;
    if (rec_.left_stamps.size() <= size_t(pairs_)) return false;  // until it has looped
    for (const ros::Time& t : checked) {
      if (!rec_.disparity_stamps.count(t) || !rec_.points_stamps.count(t)) return false;
    }
    return true;
  }, timeout_)) << "within " << timeout_ << " s";

  std::lock_guard<std::mutex> lock(rec_.mutex);
  ASSERT_EQ(int(checked.size()), check_pairs_);
  for (const ros::Time& t : checked) {
    EXPECT_TRUE(rec_.disparity_stamps.count(t)) << "no disparity for the pair stamped " << t;
    EXPECT_TRUE(rec_.points_stamps.count(t)) << "no points2 for the pair stamped " << t;
    EXPECT_TRUE(rec_.right_stamps.count(t)) << "right/image_raw lacks the stamp " << t;
    ASSERT_TRUE(rec_.left_infos.count(t) && rec_.right_infos.count(t)) << "camera_info missing for " << t;
    const sensor_msgs::CameraInfo& l = rec_.left_infos[t];
    const sensor_msgs::CameraInfo& r = rec_.right_infos[t];
    EXPECT_EQ(l.width, uint32_t(kWidth));
    EXPECT_EQ(l.height, uint32_t(kHeight));
    EXPECT_DOUBLE_EQ(l.K[0], kFocal);
    EXPECT_DOUBLE_EQ(l.P[3], 0.0);
    EXPECT_NEAR(r.P[3], -kFocal * kBaseline, 1e-9);  // the URL's baseline
    EXPECT_EQ(l.header.frame_id, "left_camera_optical_frame");
    EXPECT_EQ(r.header.frame_id, "right_camera_optical_frame");
  }
  // Content and order: each left image is a file's, the index advancing by one (mod pairs).
  EXPECT_TRUE(rec_.content_problems.empty()) << rec_.content_problems.size() << " problem(s), first: "
                                             << (rec_.content_problems.empty() ? "" : rec_.content_problems[0]);
  for (size_t i = 1; i < rec_.left_indices.size(); ++i) {
    EXPECT_EQ(rec_.left_indices[i], (rec_.left_indices[i - 1] + 1) % pairs_) << "left image " << i;
  }
  EXPECT_GT(rec_.left_stamps.size(), size_t(pairs_)) << "the sequence did not loop";
}

// loop off (a dataset replayed once): every pair reaches disparity and points2 exactly once,
// the first one too. Only the outputs are subscribed, as `rosbag record` of them would, so the
// capture starts when the lazily subscribing chain has connected back to it.
TEST_F(CapturePipeline, EveryPairExactlyOnceWithLoopOff) {
  if (!ros::NodeHandle("~").param("loop_off", false)) GTEST_SKIP() << "only with loop off (~loop_off)";
  ros::NodeHandle nh(ns_);
  ros::AsyncSpinner spinner(2);
  spinner.start();
  std::vector<ros::Time> disparity, points;  // in arrival order
  ros::Subscriber subs[] = {
      nh.subscribe<stereo_msgs::DisparityImage>("disparity", 20, [&](const stereo_msgs::DisparityImageConstPtr& m) {
        std::lock_guard<std::mutex> lock(rec_.mutex);
        disparity.push_back(m->header.stamp);
      }),
      nh.subscribe<sensor_msgs::PointCloud2>("points2", 20, [&](const sensor_msgs::PointCloud2ConstPtr& m) {
        std::lock_guard<std::mutex> lock(rec_.mutex);
        points.push_back(m->header.stamp);
      })};
  (void)subs;
  const bool all = waitFor([&] { return int(disparity.size()) >= pairs_ && int(points.size()) >= pairs_; }, timeout_);
  ros::WallDuration(3.0).sleep();  // anything more (a repeat) would come within a few periods
  std::lock_guard<std::mutex> lock(rec_.mutex);
  EXPECT_TRUE(all) << "within " << timeout_ << " s: " << disparity.size() << " disparity and " << points.size()
                   << " points2 of " << pairs_ << " pairs";
  EXPECT_EQ(int(disparity.size()), pairs_) << "disparity messages";
  EXPECT_EQ(int(points.size()), pairs_) << "points2 messages";
  const std::set<ros::Time> disparity_stamps(disparity.begin(), disparity.end());
  const std::set<ros::Time> points_stamps(points.begin(), points.end());
  EXPECT_EQ(int(disparity_stamps.size()), pairs_) << "distinct disparity stamps";
  EXPECT_EQ(disparity_stamps, points_stamps) << "disparity and points2 of other pairs";
}

TEST_F(CapturePipeline, SetCameraInfoStoresTheCalibration) {
  if (!set_camera_info_) GTEST_SKIP() << "set_camera_info false for this source";
  ros::NodeHandle nh(ns_);
  ros::AsyncSpinner spinner(2);
  spinner.start();
  ros::Subscriber sub = nh.subscribe<sensor_msgs::CameraInfo>("left/camera_info", 20, [this](const sensor_msgs::CameraInfoConstPtr& m) {
    std::lock_guard<std::mutex> lock(rec_.mutex);
    rec_.left_infos[m->header.stamp] = *m;
  });
  ASSERT_TRUE(waitFor([&] { return !rec_.left_infos.empty(); }, timeout_)) << "no left/camera_info";

  ros::ServiceClient client = nh.serviceClient<sensor_msgs::SetCameraInfo>("left/set_camera_info");
  ASSERT_TRUE(client.waitForExistence(ros::Duration(10.0))) << ns_ << "/left/set_camera_info missing";
  sensor_msgs::SetCameraInfo srv;
  srv.request.camera_info = tools::makeRectifiedCameraInfo(kWidth, kHeight, 612.5, 320.0, 276.0, 0.0);
  ASSERT_TRUE(client.call(srv));
  ASSERT_TRUE(srv.response.success) << srv.response.status_message;
  const ros::Time after = ros::Time::now();

  sensor_msgs::CameraInfo stored;
  const Status loaded = tools::loadCameraInfoYaml(dir_ + "/left.yaml", &stored);
  ASSERT_TRUE(loaded.ok()) << loaded.message();
  EXPECT_DOUBLE_EQ(stored.K[0], 612.5);
  EXPECT_DOUBLE_EQ(stored.K[2], 320.0);
  ASSERT_TRUE(waitFor([&] {
    for (const auto& kv : rec_.left_infos) {
      if (kv.first > after && kv.second.K[0] == 612.5) return true;
    }
    return false;
  }, timeout_)) << "no left/camera_info with the new calibration";
  // Diagnostics name the capture as streaming, without error.
  ros::Subscriber diag = ros::NodeHandle().subscribe<diagnostic_msgs::DiagnosticArray>(
      "/diagnostics", 20, [this](const diagnostic_msgs::DiagnosticArrayConstPtr& m) {
        for (const auto& s : m->status) {
          if (s.name.find("capture: capture") == std::string::npos) continue;
          std::lock_guard<std::mutex> lock(rec_.mutex);
          rec_.diagnostics_summary = s.message;
          rec_.diagnostics_level = s.level;
        }
      });
  ASSERT_TRUE(waitFor([&] { return !rec_.diagnostics_summary.empty(); }, 10.0)) << "no capture diagnostics";
  EXPECT_EQ(rec_.diagnostics_level, diagnostic_msgs::DiagnosticStatus::OK) << rec_.diagnostics_summary;
  EXPECT_EQ(rec_.diagnostics_summary, "streaming");
}

// mode failure: a source that cannot be opened (the .test names a missing device). The
// nodelet stays up (its services answer), reports diagnostics ERROR naming the device, and
// keeps retrying (the error is reported again after retry_period).
TEST_F(CapturePipeline, UnopenableSourceIsReportedAndRetried) {
  if (mode_ != "failure") GTEST_SKIP() << "only for mode failure";
  std::string device = "/dev/video_nonexistent";
  ros::NodeHandle("~").param("device", device, device);
  ros::NodeHandle nh(ns_);
  ros::AsyncSpinner spinner(2);
  spinner.start();
  int errors = 0;
  long first_attempts = -1, last_attempts = -1;
  ros::Subscriber image = nh.subscribe<sensor_msgs::Image>("left/image_raw", 1, [this](const sensor_msgs::ImageConstPtr&) { (void)this; });
  ros::Subscriber diag = ros::NodeHandle().subscribe<diagnostic_msgs::DiagnosticArray>(
      "/diagnostics", 20, [&](const diagnostic_msgs::DiagnosticArrayConstPtr& m) {
        for (const auto& s : m->status) {
          if (s.name.find("capture: capture") == std::string::npos) continue;
          std::lock_guard<std::mutex> lock(rec_.mutex);
          rec_.diagnostics_summary = s.message;
          rec_.diagnostics_level = s.level;
          if (s.level == diagnostic_msgs::DiagnosticStatus::ERROR) ++errors;
          for (const auto& kv : s.values) {
            if (kv.key != "open attempts") continue;
            last_attempts = std::atol(kv.value.c_str());
            if (first_attempts < 0) first_attempts = last_attempts;
          }
        }
      });
  // Three ERROR reports, and the attempts to open going on meanwhile (retry_period 0.5 s).
  ASSERT_TRUE(waitFor([&] { return errors >= 3 && first_attempts >= 1 && last_attempts >= first_attempts + 2; }, timeout_))
      << "last capture diagnostics: " << rec_.diagnostics_summary << ", open attempts " << first_attempts
      << " .. " << last_attempts;
  {
    std::lock_guard<std::mutex> lock(rec_.mutex);
    EXPECT_NE(rec_.diagnostics_summary.find("no such device " + device), std::string::npos) << rec_.diagnostics_summary;
  }
  // Still serving: the calibration service answers.
  ros::ServiceClient client = nh.serviceClient<sensor_msgs::SetCameraInfo>("right/set_camera_info");
  ASSERT_TRUE(client.waitForExistence(ros::Duration(10.0)));
  EXPECT_TRUE(ros::service::exists(ns_ + "/left/set_camera_info", false));
}

}  // namespace
}  // namespace embedded_stereo

int main(int argc, char** argv) {
  for (int i = 1; i + 1 < argc; ++i) {
    if (std::string(argv[i]) == "--prepare") {
      const int pairs = i + 2 < argc ? std::atoi(argv[i + 2]) : 4;
      return embedded_stereo::prepare(argv[i + 1], pairs > 0 ? pairs : 4);
    }
  }
  ::testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "capture_pipeline_test");
  ros::NodeHandle nh;
  const int result = RUN_ALL_TESTS();
  std::string dir;  // the prepared data, removed once every test has run
  if (ros::NodeHandle("~").getParam("dir", dir) && dir.rfind("/tmp/", 0) == 0) {
    std::system(("rm -rf '" + dir + "'").c_str());
  }
  return result;
}
