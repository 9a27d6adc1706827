// Geometric disparity -> REP 118 depth image.
#pragma once

#include <string>

#include <opencv2/core.hpp>
#include <sensor_msgs/CameraInfo.h>
#include <sensor_msgs/Image.h>
#include <std_msgs/Header.h>

#include "embedded_stereo/core/status.h"
#include "embedded_stereo/ros/stereo_geometry.h"

namespace embedded_stereo {

// REP 118 depth encodings.
enum class DepthEncoding {
  kMetres32F,        // "32FC1": float metres, NaN where invalid
  kMillimetres16U,   // "16UC1": uint16 millimetres rounded, 0 where invalid or beyond 65535 mm
};

// Parses "32FC1" or "16UC1"; anything else is an error naming both.
Status parseDepthEncoding(const std::string& name, DepthEncoding* out);
const char* toString(DepthEncoding encoding);

// Depth Z = f T / d (core depthFromDisparity(), f = geometry.fx, T = geometry.baseline in
// metres) of every pixel of `geometric_disparity` (CV_32FC1, NaN invalid, of geometry.size);
// non-positive disparities are invalid. Fails on a wrong type or size.
Status toDepthImage(const cv::Mat& geometric_disparity, const StereoGeometry& geometry,
                    DepthEncoding encoding, const std_msgs::Header& header,
                    sensor_msgs::Image* depth);

// The camera_info published beside the depth image (depth/camera_info, as openni2 and
// depth_image_proc lay it out): the rectified left camera of `left_info` (the one the
// disparity was computed with). K is the left projection P's 3x3 part, no distortion
// (plumb_bob, D zero), R identity, P and the binning and ROI as in `left_info`; the header is
// the depth image's (same stamp and frame) and the size that of the depth image.
void toDepthCameraInfo(const sensor_msgs::CameraInfo& left_info, const std_msgs::Header& header,
                       uint32_t width, uint32_t height, sensor_msgs::CameraInfo* depth_info);

}  // namespace embedded_stereo
