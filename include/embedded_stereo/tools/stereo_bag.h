// Writing stereo rosbags: image files -> sensor_msgs/Image, and stereo frames -> a bag with
// /stereo/{left,right}/{image_raw,camera_info}, as the pipeline and its tests read them.
#pragma once

#include <string>
#include <vector>

#include <opencv2/core.hpp>
#include <ros/time.h>
#include <sensor_msgs/CameraInfo.h>
#include <sensor_msgs/Image.h>

#include "embedded_stereo/core/status.h"

namespace embedded_stereo {
namespace tools {

// Converts an 8-bit image as cv::imread gives it (grey, BGR or BGRA) to a message of
// `encoding` ("mono8", "bgr8" or "rgb8"), converting colour as needed. Header left empty.
Status toImageMessage(const cv::Mat& image, const std::string& encoding, sensor_msgs::Image* msg);
// Reads an image file and converts it as above.
Status loadImageMessage(const std::string& path, const std::string& encoding,
                        sensor_msgs::Image* msg);

// One stereo frame: images as cv::imread gives them and their calibrations (the frame_id of
// each image is its camera_info's header.frame_id).
struct StereoBagFrame {
  cv::Mat left, right;
  sensor_msgs::CameraInfo left_info, right_info;
};

struct StereoBagOptions {
  std::string path;                      // output .bag
  std::string topic_namespace = "/stereo";
  std::string encoding = "bgr8";         // mono8 | bgr8 | rgb8
  double rate_hz = 10.0;                 // stamps advance by 1 / rate_hz, > 0
  int loops = 1;                         // the frame list is written this many times, >= 1
  ros::Time start{1600000000, 0};        // stamp of the first frame
};

// Writes loops x frames stereo frames; frame i is stamped start + i / rate_hz, left and right
// with the same stamp (also the bag's receive time). Image sizes must equal their camera_info's
// width x height. `frames_written` (optional) counts stereo frames.
Status writeStereoBag(const std::vector<StereoBagFrame>& frames, const StereoBagOptions& options,
                      int* frames_written = nullptr);

}  // namespace tools
}  // namespace embedded_stereo
