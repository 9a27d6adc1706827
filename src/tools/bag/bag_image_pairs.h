// Stereo pairs read from a rosbag: <namespace>/left/image_raw and <namespace>/right/image_raw
// messages with equal header stamps (as make_stereo_bag and the capture nodelet record them),
// as grey images, for tools that work on pairs (estimate_affine --bag).
#pragma once

#include <string>
#include <vector>

#include <opencv2/core.hpp>
#include <ros/time.h>

#include "embedded_stereo/core/status.h"

namespace embedded_stereo {
namespace tools {

struct BagImagePair {
  cv::Mat left, right;  // CV_8UC1 (16-bit images are scaled to 8 bits)
  ros::Time stamp;
};

// Reads at most `max_pairs` (>= 1) pairs, spread evenly over the pairs the bag holds (the
// first and the last among them). Fails with the reason: unreadable bag, no such topics, no
// pair with equal stamps, an image the pipeline would refuse (named with its stamp).
Status readBagImagePairs(const std::string& path, const std::string& topic_namespace, int max_pairs,
                         std::vector<BagImagePair>* pairs);

}  // namespace tools
}  // namespace embedded_stereo
