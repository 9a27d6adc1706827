// Geometric disparity + rectified colour image -> organized sensor_msgs/PointCloud2.
#pragma once

#include <opencv2/core.hpp>
#include <sensor_msgs/PointCloud2.h>
#include <std_msgs/Header.h>

#include "embedded_stereo/core/grey_image.h"
#include "embedded_stereo/core/status.h"
#include "embedded_stereo/ros/stereo_geometry.h"

namespace embedded_stereo {

// Fills `cloud` as an organized cloud of geometry.size (height = rows, width = cols,
// is_dense = false) with float32 fields x, y, z, rgb (16 bytes per point), in the left
// camera's optical frame (metres):
//   Z = fx T / d,  X = (u - cx_left) Z / fx,  Y = (v - cy_left) Z / fy,
// d from `geometric_disparity` (CV_32FC1, NaN invalid). Invalid or non-positive d gives
// x = y = z = NaN. rgb is packed as rviz expects: the bytes of uint32 (r << 16 | g << 8 | b)
// stored in a float. `colour` (of `colour_encoding`, same size) gives r, g, b; mono is grey,
// mono16 uses its high byte. Fails on wrong types or sizes.
Status toPointCloud(const cv::Mat& geometric_disparity, const cv::Mat& colour,
                    PixelEncoding colour_encoding, const StereoGeometry& geometry,
                    const std_msgs::Header& header, sensor_msgs::PointCloud2* cloud);

}  // namespace embedded_stereo
