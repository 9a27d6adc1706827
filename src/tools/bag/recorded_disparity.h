// Disparity maps recorded elsewhere, to evaluate them like a configuration: from a rosbag
// (stereo_msgs/DisparityImage on a topic, as the pipeline publishes it) or from a file.
#pragma once

#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "embedded_stereo/core/status.h"

namespace embedded_stereo {
namespace tools {

// Reads every stereo_msgs/DisparityImage on `topic` in the bag at `path`, in bag order, as
// CV_32FC1 pixel disparities (NaN invalid): the message carries the geometric disparity
// d - (cx_l - cx_r) (disparity.h), so `cx_offset` = cx_l - cx_r (pixels) is added back.
// Values below the message's min_disparity are invalid. At most `max_frames` (> 0) are read.
// Fails if the bag cannot be opened or holds no such message.
Status readBagDisparities(const std::string& path, const std::string& topic, double cx_offset,
                          int max_frames, std::vector<cv::Mat>* disparities);

}  // namespace tools
}  // namespace embedded_stereo
