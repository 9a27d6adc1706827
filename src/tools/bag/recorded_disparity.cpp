#include "bag/recorded_disparity.h"

#include <cmath>
#include <limits>

#include <rosbag/bag.h>
#include <rosbag/view.h>
#include <stereo_msgs/DisparityImage.h>

#include "embedded_stereo/ros/disparity_image_conversion.h"

namespace embedded_stereo {
namespace tools {

Status readBagDisparities(const std::string& path, const std::string& topic, double cx_offset,
                          int max_frames, std::vector<cv::Mat>* disparities) {
  disparities->clear();
  rosbag::Bag bag;
  try {
    bag.open(path, rosbag::bagmode::Read);
  } catch (const std::exception& e) {
    return Status::Error("cannot open bag " + path + ": " + e.what());
  }
  try {
    rosbag::View view(bag, rosbag::TopicQuery(topic));
    for (const rosbag::MessageInstance& m : view) {
      if (static_cast<int>(disparities->size()) >= max_frames) break;
      const stereo_msgs::DisparityImage::ConstPtr msg = m.instantiate<stereo_msgs::DisparityImage>();
      if (!msg) {
        return Status::Error("topic " + topic + " in " + path + " is not stereo_msgs/DisparityImage");
      }
      cv::Mat geometric;
      const Status s = viewDisparityImage(*msg, &geometric);
      if (!s.ok()) return Status::Error(path + ": " + s.message());
      cv::Mat pixel(geometric.size(), CV_32FC1);
      for (int y = 0; y < pixel.rows; ++y) {
        const float* g = geometric.ptr<float>(y);
        float* p = pixel.ptr<float>(y);
        for (int x = 0; x < pixel.cols; ++x) {
          const bool valid = std::isfinite(g[x]) && g[x] >= msg->min_disparity;
          p[x] = valid ? static_cast<float>(g[x] + cx_offset)
                       : std::numeric_limits<float>::quiet_NaN();
        }
      }
      disparities->push_back(pixel);
    }
  } catch (const std::exception& e) {
    return Status::Error("cannot read bag " + path + ": " + e.what());
  }
  if (disparities->empty()) return Status::Error("no message on " + topic + " in " + path);
  return Status::Ok();
}

}  // namespace tools
}  // namespace embedded_stereo
