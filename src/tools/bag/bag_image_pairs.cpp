#include "bag/bag_image_pairs.h"

#include <algorithm>
#include <map>
#include <set>

#include <rosbag/bag.h>
#include <rosbag/view.h>
#include <sensor_msgs/Image.h>

#include "embedded_stereo/ros/image_conversion.h"

namespace embedded_stereo {
namespace tools {
namespace {

Status toGreyCopy(const sensor_msgs::Image& image, const std::string& what, cv::Mat* grey_out) {
  cv::Mat view, buffer, grey;
  PixelEncoding encoding;
  Status s = viewImage(image, &view, &encoding);
  if (s) s = toGrey(view, encoding, &buffer, &grey);
  if (!s) return Status::Error(what + ": " + s.message());
  if (grey.depth() == CV_16U) {
    grey.convertTo(*grey_out, CV_8U, 1.0 / 256.0);
  } else {
    *grey_out = grey.clone();  // `view` points into the message
  }
  return Status::Ok();
}

}  // namespace

Status readBagImagePairs(const std::string& path, const std::string& topic_namespace, int max_pairs,
                         std::vector<BagImagePair>* pairs) {
  pairs->clear();
  if (max_pairs < 1) return Status::Error("the number of pairs to read must be >= 1");
  std::string ns = topic_namespace;
  while (!ns.empty() && ns.back() == '/') ns.pop_back();
  const std::string left_topic = ns + "/left/image_raw", right_topic = ns + "/right/image_raw";
  try {
    rosbag::Bag bag;
    bag.open(path, rosbag::bagmode::Read);
    // First pass: the stamps of each side; pairs are the stamps both have.
    std::set<ros::Time> left_stamps, right_stamps;
    {
      rosbag::View view(bag, rosbag::TopicQuery(std::vector<std::string>{left_topic, right_topic}));
      if (view.size() == 0)
        return Status::Error("bag '" + path + "' has no messages on " + left_topic + " or " + right_topic);
      for (const rosbag::MessageInstance& m : view) {
        const sensor_msgs::Image::ConstPtr image = m.instantiate<sensor_msgs::Image>();
        if (!image) continue;
        (m.getTopic() == left_topic ? left_stamps : right_stamps).insert(image->header.stamp);
      }
    }
    std::vector<ros::Time> both;
    std::set_intersection(left_stamps.begin(), left_stamps.end(), right_stamps.begin(), right_stamps.end(),
                          std::back_inserter(both));
    if (both.empty())
      return Status::Error("bag '" + path + "' has " + std::to_string(left_stamps.size()) + " left and " +
                           std::to_string(right_stamps.size()) +
                           " right images but no pair with equal stamps");
    std::set<ros::Time> chosen;
    const size_t n = std::min<size_t>(static_cast<size_t>(max_pairs), both.size());
    for (size_t i = 0; i < n; ++i) chosen.insert(both[n == 1 ? 0 : i * (both.size() - 1) / (n - 1)]);
    // Second pass: the chosen pairs' images.
    std::map<ros::Time, BagImagePair> found;
    rosbag::View view(bag, rosbag::TopicQuery(std::vector<std::string>{left_topic, right_topic}));
    for (const rosbag::MessageInstance& m : view) {
      const sensor_msgs::Image::ConstPtr image = m.instantiate<sensor_msgs::Image>();
      if (!image || !chosen.count(image->header.stamp)) continue;
      const bool left = m.getTopic() == left_topic;
      BagImagePair& pair = found[image->header.stamp];
      pair.stamp = image->header.stamp;
      const Status s = toGreyCopy(*image, (left ? left_topic : right_topic) + " at " +
                                              std::to_string(image->header.stamp.toSec()),
                                  left ? &pair.left : &pair.right);
      if (!s) return s;
    }
    for (auto& entry : found)
      if (!entry.second.left.empty() && !entry.second.right.empty()) pairs->push_back(entry.second);
  } catch (const std::exception& e) {  // rosbag::BagException and friends
    return Status::Error("cannot read bag '" + path + "': " + e.what());
  }
  if (pairs->empty()) return Status::Error("bag '" + path + "': no complete pair read");
  return Status::Ok();
}

}  // namespace tools
}  // namespace embedded_stereo
