// Calibration YAML <-> CameraInfo, image messages, and stereo bags written by writeStereoBag()
// and by the make_stereo_bag command, read back with rosbag.
#include "embedded_stereo/tools/stereo_bag.h"

#include <fstream>

#include <filesystem>
#include <limits>

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>
#include <rosbag/bag.h>
#include <rosbag/view.h>

#include "../support/test_data.h"
#include "embedded_stereo/tools/camera_info_yaml.h"
#include "embedded_stereo/tools/make_stereo_bag.h"
#include "embedded_stereo/tools/stereo_match.h"
#include "tool_test_support.h"

namespace embedded_stereo {
namespace tools {
namespace {

using tool_testing::runTool;
using tool_testing::TemporaryFolder;

// A calibration as camera_calibration writes it.
const char* kRightCalibration = R"(image_width: 64
image_height: 48
camera_name: right
camera_matrix:
  rows: 3
  cols: 3
  data: [500, 0, 31.5, 0, 500, 23.5, 0, 0, 1]
distortion_model: plumb_bob
distortion_coefficients:
  rows: 1
  cols: 5
  data: [0.1, -0.01, 0, 0, 0]
rectification_matrix:
  rows: 3
  cols: 3
  data: [1, 0, 0, 0, 1, 0, 0, 0, 1]
projection_matrix:
  rows: 3
  cols: 4
  data: [500, 0, 30.5, -50, 0, 500, 23.5, 0, 0, 0, 1, 0]
)";

TEST(CameraInfoYamlTest, ParsesTheCameraCalibrationFormat) {
  sensor_msgs::CameraInfo info;
  std::string name;
  const Status s = parseCameraInfoYaml(kRightCalibration, "right.yaml", &info, &name);
  ASSERT_TRUE(s.ok()) << s.message();
  EXPECT_EQ(name, "right");
  EXPECT_EQ(info.width, 64u);
  EXPECT_EQ(info.height, 48u);
  EXPECT_EQ(info.distortion_model, "plumb_bob");
  ASSERT_EQ(info.D.size(), 5u);
  EXPECT_DOUBLE_EQ(info.D[0], 0.1);
  EXPECT_DOUBLE_EQ(info.K[2], 31.5);
  EXPECT_DOUBLE_EQ(info.P[2], 30.5);
  EXPECT_DOUBLE_EQ(info.P[3], -50.0);  // Tx = -f * baseline: 0.1 m
}

TEST(CameraInfoYamlTest, WritesWhatItReads) {
  sensor_msgs::CameraInfo info = makeRectifiedCameraInfo(1282, 1110, 1000.0, 640.5, 554.5, 0.1);
  EXPECT_DOUBLE_EQ(info.P[3], -100.0);
  TemporaryFolder folder("camera_info_yaml_test");
  ASSERT_TRUE(saveCameraInfoYaml(folder.file("c.yaml"), info, "aloe_right").ok());
  sensor_msgs::CameraInfo read;
  std::string name;
  ASSERT_TRUE(loadCameraInfoYaml(folder.file("c.yaml"), &read, &name).ok());
  EXPECT_EQ(name, "aloe_right");
  EXPECT_EQ(read.width, info.width);
  EXPECT_EQ(read.height, info.height);
  EXPECT_EQ(read.K, info.K);
  EXPECT_EQ(read.R, info.R);
  EXPECT_EQ(read.P, info.P);
  EXPECT_EQ(read.D, info.D);
}

TEST(CameraInfoYamlTest, RefusesIncompleteOrMisshapenCalibrations) {
  sensor_msgs::CameraInfo info;
  const std::string good = kRightCalibration;
  const auto replaced = [&good](const std::string& from, const std::string& to) {
    std::string t = good;
    t.replace(t.find(from), from.size(), to);
    return t;
  };
  struct Case { std::string text; const char* expect; };
  for (const Case& c : {Case{"", "map"}, Case{"[1, 2]", "map"},
                        Case{replaced("image_width: 64", "image_width: -4"), "positive"},
                        Case{replaced("image_width: 64", "image_width: wide"), "image_width"},
                        Case{replaced("data: [500, 0, 31.5, 0, 500, 23.5, 0, 0, 1]", "data: [1, 2]"),
                             "camera_matrix"},
                        Case{replaced("  rows: 3\n  cols: 4", "  rows: 3\n  cols: 3"),
                             "projection_matrix"},
                        Case{replaced("projection_matrix", "projection"), "projection_matrix"}}) {
    const Status s = parseCameraInfoYaml(c.text, "bad.yaml", &info);
    EXPECT_FALSE(s.ok()) << c.text;
    EXPECT_NE(s.message().find(c.expect), std::string::npos) << s.message();
    EXPECT_NE(s.message().find("bad.yaml"), std::string::npos) << s.message();
  }
  EXPECT_FALSE(loadCameraInfoYaml("/nonexistent/calibration.yaml", &info).ok());
}

TEST(StereoBagTest, ImageMessagesConvertColour) {
  cv::Mat bgr(2, 3, CV_8UC3, cv::Scalar(10, 20, 30));  // b, g, r
  sensor_msgs::Image msg;
  ASSERT_TRUE(toImageMessage(bgr, "rgb8", &msg).ok());
  EXPECT_EQ(msg.encoding, "rgb8");
  EXPECT_EQ(msg.width, 3u);
  EXPECT_EQ(msg.step, 9u);
  EXPECT_EQ(msg.data[0], 30);
  ASSERT_TRUE(toImageMessage(bgr, "mono8", &msg).ok());
  EXPECT_EQ(msg.encoding, "mono8");
  EXPECT_EQ(msg.data.size(), 6u);
  ASSERT_TRUE(toImageMessage(cv::Mat(2, 3, CV_8UC1, cv::Scalar(7)), "bgr8", &msg).ok());
  EXPECT_EQ(msg.data[2], 7);
  EXPECT_FALSE(toImageMessage(bgr, "yuv422", &msg).ok());
  EXPECT_FALSE(toImageMessage(cv::Mat(), "bgr8", &msg).ok());
  EXPECT_FALSE(toImageMessage(cv::Mat(2, 2, CV_16UC1), "mono8", &msg).ok());
}

// Frames of a 64x48 pair, with its calibrations.
std::vector<StereoBagFrame> twoFrames() {
  std::vector<StereoBagFrame> frames(2);
  for (int i = 0; i < 2; ++i) {
    frames[i].left = testing_support::randomImage(48, 64, CV_8UC3, 10 + i);
    frames[i].right = testing_support::randomImage(48, 64, CV_8UC3, 20 + i);
    frames[i].left_info = makeRectifiedCameraInfo(64, 48, 500, 31.5, 23.5, 0.0);
    frames[i].right_info = makeRectifiedCameraInfo(64, 48, 500, 31.5, 23.5, 0.1);
    frames[i].left_info.header.frame_id = "left_optical";
    frames[i].right_info.header.frame_id = "right_optical";
  }
  return frames;
}

TEST(StereoBagTest, WritesLoopedFramesWithSharedStampsAtTheRate) {
  TemporaryFolder folder("stereo_bag_test");
  StereoBagOptions options;
  options.path = folder.file("s.bag");
  options.rate_hz = 4.0;
  options.loops = 3;
  options.encoding = "mono8";
  int written = 0;
  const Status s = writeStereoBag(twoFrames(), options, &written);
  ASSERT_TRUE(s.ok()) << s.message();
  EXPECT_EQ(written, 6);

  rosbag::Bag bag(options.path, rosbag::bagmode::Read);
  std::map<std::string, std::vector<ros::Time>> stamps;
  for (const rosbag::MessageInstance& m : rosbag::View(bag)) {
    if (auto image = m.instantiate<sensor_msgs::Image>()) {
      EXPECT_EQ(image->encoding, "mono8");
      EXPECT_EQ(image->width, 64u);
      EXPECT_EQ(image->header.frame_id,
                m.getTopic().find("left") != std::string::npos ? "left_optical" : "right_optical");
      stamps[m.getTopic()].push_back(image->header.stamp);
    } else if (auto info = m.instantiate<sensor_msgs::CameraInfo>()) {
      stamps[m.getTopic()].push_back(info->header.stamp);
    }
    EXPECT_EQ(m.getTime(), stamps[m.getTopic()].back()) << "bag time = header stamp";
  }
  ASSERT_EQ(stamps.size(), 4u);
  for (const char* topic : {"/stereo/left/image_raw", "/stereo/right/image_raw",
                            "/stereo/left/camera_info", "/stereo/right/camera_info"}) {
    ASSERT_EQ(stamps[topic].size(), 6u) << topic;
    for (int i = 0; i < 6; ++i) {
      EXPECT_EQ(stamps[topic][i], options.start + ros::Duration(i * 0.25)) << topic << " " << i;
    }
  }
}

TEST(StereoBagTest, RefusesSizeMismatchAndBadOptions) {
  TemporaryFolder folder("stereo_bag_test");
  StereoBagOptions options;
  options.path = folder.file("s.bag");
  std::vector<StereoBagFrame> frames = twoFrames();
  frames[1].right_info.width = 65;
  const Status s = writeStereoBag(frames, options);
  EXPECT_FALSE(s.ok());
  EXPECT_NE(s.message().find("frame 1"), std::string::npos) << s.message();
  options.rate_hz = 0;
  EXPECT_FALSE(writeStereoBag(twoFrames(), options).ok());
  options.rate_hz = 10;
  options.loops = 0;
  EXPECT_FALSE(writeStereoBag(twoFrames(), options).ok());
  options.loops = 1;
  EXPECT_FALSE(writeStereoBag({}, options).ok());
}

TEST(MakeStereoBagTest, WritesABagFromFilesAndAListAndRefusesBadArguments) {
  TemporaryFolder folder("make_stereo_bag_test");
  const std::vector<StereoBagFrame> frames = twoFrames();
  ASSERT_TRUE(cv::imwrite(folder.file("l0.png"), frames[0].left));
  ASSERT_TRUE(cv::imwrite(folder.file("r0.png"), frames[0].right));
  ASSERT_TRUE(cv::imwrite(folder.file("l1.png"), frames[1].left));
  ASSERT_TRUE(cv::imwrite(folder.file("r1.png"), frames[1].right));
  ASSERT_TRUE(saveCameraInfoYaml(folder.file("left.yaml"), frames[0].left_info, "left").ok());
  ASSERT_TRUE(saveCameraInfoYaml(folder.file("right.yaml"), frames[0].right_info, "right").ok());
  std::ofstream(folder.file("pairs.txt")) << "# left right\nl0.png r0.png\n\nl1.png r1.png\n";
  const std::vector<std::string> common = {"--left-info", folder.file("left.yaml"), "--right-info",
                                           folder.file("right.yaml")};
  auto with = [&common](std::vector<std::string> a) {
    a.insert(a.end(), common.begin(), common.end());
    return a;
  };
  auto run = runTool(&runMakeStereoBag, "make_stereo_bag",
                     with({"--list", folder.file("pairs.txt"), "--left", folder.file("l0.png"),
                           "--right", folder.file("r0.png"), "--rate", "5", "--loop", "2",
                           "--output", folder.file("out.bag")}));
  ASSERT_EQ(run.exit_code, kExitOk) << run.err;
  EXPECT_NE(run.out.find("wrote 6 stereo frames"), std::string::npos) << run.out;
  rosbag::Bag bag(folder.file("out.bag"), rosbag::bagmode::Read);
  rosbag::View left(bag, rosbag::TopicQuery("/stereo/left/image_raw"));
  EXPECT_EQ(left.size(), 6u);
  const auto first = left.begin()->instantiate<sensor_msgs::Image>();
  EXPECT_EQ(first->encoding, "bgr8");
  EXPECT_EQ(first->header.frame_id, "stereo_left_optical");

  for (const auto& bad : std::vector<std::vector<std::string>>{
           {"--output", folder.file("x.bag")},                                      // no pairs
           with({"--left", folder.file("l0.png"), "--output", folder.file("x.bag")}),  // no right
           with({"--left", folder.file("l0.png"), "--right", folder.file("r0.png")}),  // no output
           with({"--left", folder.file("l0.png"), "--right", folder.file("r0.png"), "--output",
                 folder.file("x.bag"), "--rate", "0"}),
           with({"--left", folder.file("l0.png"), "--right", folder.file("r0.png"), "--output",
                 folder.file("x.bag"), "--encoding", "yuv"}),
           with({"--bogus", "1"})}) {
    run = runTool(&runMakeStereoBag, "make_stereo_bag", bad);
    EXPECT_EQ(run.exit_code, kExitBadUsage) << run.err;
    EXPECT_NE(run.err.find("usage: make_stereo_bag"), std::string::npos);
  }
  run = runTool(&runMakeStereoBag, "make_stereo_bag",
                with({"--left", folder.file("missing.png"), "--right", folder.file("r0.png"),
                      "--output", folder.file("x.bag")}));
  EXPECT_EQ(run.exit_code, kExitFailure);
}

// Issue 7: bags were written with NaN in P, a negative baseline or an invalid namespace, which
// the pipeline then refused (or worse, published) frame by frame.
TEST(MakeStereoBagTest, RefusesCalibrationsThePipelineWouldRefuseAndInvalidNames) {
  TemporaryFolder folder("make_stereo_bag_calibration_test");
  const std::vector<StereoBagFrame> frames = twoFrames();
  ASSERT_TRUE(cv::imwrite(folder.file("l0.png"), frames[0].left));
  ASSERT_TRUE(cv::imwrite(folder.file("r0.png"), frames[0].right));
  auto writeInfos = [&](sensor_msgs::CameraInfo left, sensor_msgs::CameraInfo right) {
    ASSERT_TRUE(saveCameraInfoYaml(folder.file("left.yaml"), left, "left").ok());
    ASSERT_TRUE(saveCameraInfoYaml(folder.file("right.yaml"), right, "right").ok());
  };
  auto make = [&](std::vector<std::string> extra = {}) {
    std::vector<std::string> a = {"--left", folder.file("l0.png"), "--right", folder.file("r0.png"),
                                  "--left-info", folder.file("left.yaml"), "--right-info",
                                  folder.file("right.yaml"), "--output", folder.file("x.bag")};
    a.insert(a.end(), extra.begin(), extra.end());
    std::filesystem::remove(folder.file("x.bag"));
    return runTool(&runMakeStereoBag, "make_stereo_bag", a);
  };
  const sensor_msgs::CameraInfo left = frames[0].left_info, right = frames[0].right_info;
  writeInfos(left, right);
  ASSERT_EQ(make().exit_code, kExitOk);

  auto nan_p = right;
  nan_p.P[2] = std::numeric_limits<double>::quiet_NaN();
  writeInfos(left, nan_p);
  tool_testing::ToolRun run = make();
  EXPECT_EQ(run.exit_code, kExitFailure);
  EXPECT_NE(run.err.find("right camera_info has P[2] = nan"), std::string::npos) << run.err;
  EXPECT_FALSE(std::filesystem::exists(folder.file("x.bag")));

  auto huge_d = left;
  huge_d.D = {1e6, 0, 0, 0, 0};
  writeInfos(huge_d, right);
  run = make();
  EXPECT_EQ(run.exit_code, kExitFailure);
  EXPECT_NE(run.err.find("distortion coefficients"), std::string::npos) << run.err;

  auto swapped = right;
  swapped.P[3] = -swapped.P[3];
  writeInfos(left, swapped);
  run = make();
  EXPECT_EQ(run.exit_code, kExitFailure);
  EXPECT_NE(run.err.find("negative baseline"), std::string::npos) << run.err;

  writeInfos(left, right);
  for (const char* ns : {"/ste reo", "/stereo//x", "/stereo/", "/stereo-x"}) {
    run = make({"--namespace", ns});
    EXPECT_EQ(run.exit_code, kExitBadUsage) << ns;
    EXPECT_NE(run.err.find("is not a valid ROS name"), std::string::npos) << ns << ": " << run.err;
  }
  EXPECT_EQ(make({"--namespace", "/robot/stereo"}).exit_code, kExitOk);
  EXPECT_EQ(make({"--frame-id", ""}).exit_code, kExitBadUsage);
  run = make({"--list", folder.file("")});
  EXPECT_EQ(run.exit_code, kExitBadUsage);
  EXPECT_NE(run.err.find("is a directory, not a file"), std::string::npos) << run.err;
}

}  // namespace
}  // namespace tools
}  // namespace embedded_stereo
