// Image messages and stereo bag writing.
#include "embedded_stereo/tools/stereo_bag.h"

#include <cmath>

#include <cv_bridge/cv_bridge.h>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <rosbag/bag.h>

namespace embedded_stereo {
namespace tools {
namespace {

std::string sizeText(int w, int h) { return std::to_string(w) + "x" + std::to_string(h); }

}  // namespace

Status toImageMessage(const cv::Mat& image, const std::string& encoding, sensor_msgs::Image* msg) {
  if (image.empty() || image.depth() != CV_8U) return Status::Error("image must be 8-bit and non-empty");
  const int channels = image.channels();
  if (channels != 1 && channels != 3 && channels != 4) {
    return Status::Error("image must have 1, 3 or 4 channels");
  }
  cv::Mat converted;
  if (encoding == "mono8") {
    if (channels == 1) converted = image;
    else cv::cvtColor(image, converted, channels == 3 ? cv::COLOR_BGR2GRAY : cv::COLOR_BGRA2GRAY);
  } else if (encoding == "bgr8" || encoding == "rgb8") {
    const bool rgb = encoding == "rgb8";
    if (channels == 1) cv::cvtColor(image, converted, rgb ? cv::COLOR_GRAY2RGB : cv::COLOR_GRAY2BGR);
    else if (channels == 3) {
      if (rgb) cv::cvtColor(image, converted, cv::COLOR_BGR2RGB);
      else converted = image;
    } else {
      cv::cvtColor(image, converted, rgb ? cv::COLOR_BGRA2RGB : cv::COLOR_BGRA2BGR);
    }
  } else {
    return Status::Error("unsupported bag encoding '" + encoding + "' (use mono8, bgr8 or rgb8)");
  }
  cv_bridge::CvImage(std_msgs::Header(), encoding, converted).toImageMsg(*msg);
  return Status::Ok();
}

Status loadImageMessage(const std::string& path, const std::string& encoding,
                        sensor_msgs::Image* msg) {
  cv::Mat image;
  try {
    image = cv::imread(path, cv::IMREAD_COLOR);
  } catch (const cv::Exception& e) {
    return Status::Error("cannot read image '" + path + "': " + e.what());
  }
  if (image.empty()) return Status::Error("cannot read image '" + path + "'");
  const Status s = toImageMessage(image, encoding, msg);
  return s.ok() ? s : Status::Error(path + ": " + s.message());
}

Status writeStereoBag(const std::vector<StereoBagFrame>& frames, const StereoBagOptions& options,
                      int* frames_written) {
  if (frames_written) *frames_written = 0;
  if (frames.empty()) return Status::Error("no stereo frames to write");
  if (!(options.rate_hz > 0) || !std::isfinite(options.rate_hz)) {
    return Status::Error("rate must be > 0 Hz");
  }
  if (options.loops < 1) return Status::Error("loops must be >= 1");
  if (options.path.empty()) return Status::Error("no output bag path");

  // Convert every frame once, checking sizes against the calibration.
  struct Messages { sensor_msgs::Image left, right; };
  std::vector<Messages> messages(frames.size());
  for (size_t i = 0; i < frames.size(); ++i) {
    const StereoBagFrame& f = frames[i];
    const std::string which = "frame " + std::to_string(i) + ": ";
    for (const auto& side : {std::make_pair(&f.left, &f.left_info), std::make_pair(&f.right, &f.right_info)}) {
      if (side.first->cols != static_cast<int>(side.second->width) ||
          side.first->rows != static_cast<int>(side.second->height)) {
        return Status::Error(which + "image is " + sizeText(side.first->cols, side.first->rows) +
                             " but its calibration says " +
                             sizeText(side.second->width, side.second->height));
      }
    }
    Status s = toImageMessage(f.left, options.encoding, &messages[i].left);
    if (s.ok()) s = toImageMessage(f.right, options.encoding, &messages[i].right);
    if (!s.ok()) return Status::Error(which + s.message());
  }

  rosbag::Bag bag;
  try {
    bag.open(options.path, rosbag::bagmode::Write);
    const std::string ns = options.topic_namespace;
    int index = 0;
    for (int loop = 0; loop < options.loops; ++loop) {
      for (size_t i = 0; i < frames.size(); ++i, ++index) {
        const ros::Time stamp = options.start + ros::Duration(index / options.rate_hz);
        sensor_msgs::CameraInfo left_info = frames[i].left_info, right_info = frames[i].right_info;
        sensor_msgs::Image left = messages[i].left, right = messages[i].right;
        left_info.header.stamp = right_info.header.stamp = stamp;
        left_info.header.seq = right_info.header.seq = index;
        left.header = left_info.header;
        right.header = right_info.header;
        bag.write(ns + "/left/image_raw", stamp, left);
        bag.write(ns + "/left/camera_info", stamp, left_info);
        bag.write(ns + "/right/image_raw", stamp, right);
        bag.write(ns + "/right/camera_info", stamp, right_info);
        if (frames_written) ++*frames_written;
      }
    }
    bag.close();
  } catch (const std::exception& e) {
    return Status::Error("cannot write bag '" + options.path + "': " + e.what());
  }
  return Status::Ok();
}

}  // namespace tools
}  // namespace embedded_stereo
