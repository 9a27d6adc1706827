// Writes the rosbag of the synthetic rostests: the rendered stereo pair of a named scenario
// (test/support/synthetic_scene.h), stamped at a rate, with the bad frames of the sequence
// (test/support/synthetic_sequence.h) interleaved. The .test files run it from a
// <param command="..."> so that the bag exists before roslaunch starts rosbag play; it prints
// the bag path (the parameter's value) on stdout and everything else on stderr.
//
//   make_synthetic_bag_node --scenario parallel|verged --output FILE.bag
//       [--rate HZ] [--lead N] [--rounds N] [--tail N] [--namespace /stereo]
#include <rosbag/bag.h>
#include <sensor_msgs/CameraInfo.h>
#include <sensor_msgs/Image.h>
#include <sensor_msgs/image_encodings.h>

#include <cstdlib>
#include <cstring>
#include <iostream>
#include <opencv2/imgproc.hpp>
#include <string>

#include "../support/synthetic_scene.h"
#include "synthetic_messages.h"
#include "../support/synthetic_sequence.h"

namespace embedded_stereo {
namespace testing_support {
namespace {

const char* const kLeftFrame = kSyntheticLeftFrame;
const char* const kRightFrame = kSyntheticRightFrame;

// The four messages of one frame of the given kind (headers' stamps set by the caller).
StereoMessages frameMessages(SyntheticFrameKind kind, const SyntheticStereoPair& pair,
                             const SyntheticRig& rig) {
  namespace enc = sensor_msgs::image_encodings;
  StereoMessages m = goodStereoMessages(rig, pair);
  switch (kind) {
    case SyntheticFrameKind::kGood: break;
    case SyntheticFrameKind::kMismatchedSize: {
      const cv::Rect narrower(0, 0, rig.width - 16, rig.height);
      m.right = toImage(pair.right(narrower).clone(), enc::RGB8, kRightFrame);
      m.right_info.width = narrower.width;
      break;
    }
    case SyntheticFrameKind::kUnsupportedEncoding: {
      cv::Mat grey, as_float;
      cv::cvtColor(pair.left, grey, cv::COLOR_RGB2GRAY);
      grey.convertTo(as_float, CV_32F, 1.0 / 255.0);
      m.left = toImage(as_float, enc::TYPE_32FC1, kLeftFrame);
      cv::cvtColor(pair.right, grey, cv::COLOR_RGB2GRAY);
      grey.convertTo(as_float, CV_32F, 1.0 / 255.0);
      m.right = toImage(as_float, enc::TYPE_32FC1, kRightFrame);
      break;
    }
    case SyntheticFrameKind::kZeroCameraInfo:
      m.left_info = sensor_msgs::CameraInfo();
      m.left_info.header.frame_id = kLeftFrame;
      m.right_info = sensor_msgs::CameraInfo();
      m.right_info.header.frame_id = kRightFrame;
      break;
    case SyntheticFrameKind::kZeroBaseline: m.right_info.P[3] = 0.0; break;
    case SyntheticFrameKind::kTooSmall: {
      SyntheticRig tiny = rig;
      tiny.width = 6;
      tiny.height = 4;
      tiny.cx_left = tiny.cx_right = 2.5;
      tiny.cy = 1.5;
      const cv::Rect corner(0, 0, tiny.width, tiny.height);
      m.left = toImage(pair.left(corner).clone(), enc::RGB8, kLeftFrame);
      m.right = toImage(pair.right(corner).clone(), enc::RGB8, kRightFrame);
      m.left_info = toCameraInfo(leftCalibration(tiny), kLeftFrame);
      m.right_info = toCameraInfo(rightCalibration(tiny), kRightFrame);
      break;
    }
  }
  return m;
}

int usage(const std::string& problem) {
  std::cerr << "make_synthetic_bag_node: " << problem << "\n"
            << "usage: make_synthetic_bag_node --scenario parallel|verged --output FILE.bag"
               " [--rate HZ] [--lead N] [--rounds N] [--tail N] [--namespace /stereo]\n";
  return 2;
}

int run(int argc, char** argv) {
  std::string scenario, output, ns = "/stereo";
  double rate = 10.0;
  int lead = 8, rounds = 2, tail = 12;
  for (int i = 1; i < argc; ++i) {
    const std::string flag = argv[i];
    if (i + 1 >= argc) return usage("missing value after " + flag);
    const char* value = argv[++i];
    if (flag == "--scenario")
      scenario = value;
    else if (flag == "--output")
      output = value;
    else if (flag == "--namespace")
      ns = value;
    else if (flag == "--rate")
      rate = std::atof(value);
    else if (flag == "--lead")
      lead = std::atoi(value);
    else if (flag == "--rounds")
      rounds = std::atoi(value);
    else if (flag == "--tail")
      tail = std::atoi(value);
    else
      return usage("unknown option " + flag);
  }
  SyntheticRig rig;
  SyntheticSceneGeometry geometry;
  if (!syntheticScenario(scenario, &rig, &geometry))
    return usage("unknown --scenario '" + scenario + "'");
  if (output.empty()) return usage("--output is required");
  if (!(rate > 0) || lead < 0 || rounds < 0 || tail < 0)
    return usage("--rate must be > 0 and --lead/--rounds/--tail >= 0");

  const SyntheticStereoPair pair = renderSyntheticScene(rig, geometry);
  const SyntheticSequence seq = makeSyntheticSequence(lead, rounds, tail, rate);
  rosbag::Bag bag(output, rosbag::bagmode::Write);
  for (size_t i = 0; i < seq.frames.size(); ++i) {
    StereoMessages m = frameMessages(seq.frames[i], pair, rig);
    ros::Time stamp;
    stamp.fromNSec(static_cast<uint64_t>(seq.stampNanoseconds(i)));
    m.left.header.stamp = m.right.header.stamp = stamp;
    m.left_info.header.stamp = m.right_info.header.stamp = stamp;
    m.left.header.seq = m.right.header.seq = static_cast<uint32_t>(i);
    bag.write(ns + "/left/image_raw", stamp, m.left);
    bag.write(ns + "/left/camera_info", stamp, m.left_info);
    bag.write(ns + "/right/image_raw", stamp, m.right);
    bag.write(ns + "/right/camera_info", stamp, m.right_info);
  }
  bag.close();
  std::cerr << "make_synthetic_bag_node: wrote " << seq.frames.size() << " frames ("
            << seq.goodFrames() << " good) of scenario '" << scenario << "' to " << output << "\n";
  std::cout << output << std::endl;
  return 0;
}

}  // namespace
}  // namespace testing_support
}  // namespace embedded_stereo

int main(int argc, char** argv) {
  try {
    return embedded_stereo::testing_support::run(argc, argv);
  } catch (const std::exception& e) {
    std::cerr << "make_synthetic_bag_node: " << e.what() << "\n";
    return 1;
  }
}
