// What the pipeline must publish, computed by the core in the test node: the disparity
// message of a rectified pair (CpuBackend + ConfidenceFilter with the pipeline's options),
// and the comparison of two disparity images.
#pragma once

#include <cmath>
#include <cstring>
#include <string>

#include <sensor_msgs/CameraInfo.h>
#include <sensor_msgs/Image.h>
#include <stereo_msgs/DisparityImage.h>

#include "embedded_stereo/backends/cpu_backend.h"
#include "embedded_stereo/core/confidence_filter.h"
#include "embedded_stereo/ros/disparity_image_conversion.h"
#include "embedded_stereo/ros/image_conversion.h"
#include "embedded_stereo/tools/stereo_options.h"

namespace embedded_stereo {
namespace testing_support {

// The disparity message for the rectified images `left`, `right` the pipeline published,
// stamped `stamp`, with `options` (the pipeline's) and the calibration given. On error the
// message is empty and `problem` says why.
inline stereo_msgs::DisparityImage referenceDisparity(const sensor_msgs::Image& left, const sensor_msgs::Image& right,
                                                      const tools::StereoOptions& options,
                                                      const sensor_msgs::CameraInfo& left_info,
                                                      const sensor_msgs::CameraInfo& right_info,
                                                      const ros::Time& stamp, std::string* problem) {
  stereo_msgs::DisparityImage expected;
  cv::Mat left_view, right_view, left_grey, right_grey, left_buffer, right_buffer;
  PixelEncoding le, re;
  Status s = viewImage(left, &left_view, &le);
  if (s) s = viewImage(right, &right_view, &re);
  if (s) s = toGrey(left_view, le, &left_buffer, &left_grey);
  if (s) s = toGrey(right_view, re, &right_buffer, &right_grey);
  ConfidenceFilter filter;
  CpuBackend backend;
  if (s) s = filter.setOptions(options.confidence);
  if (s) s = backend.configure(options.matcher, filter.evidenceRequest());
  MatchingEvidence evidence;
  if (s) s = backend.compute(left_grey, right_grey, &evidence);
  cv::Mat disparity, confidence;
  ConfidenceStatistics statistics;
  if (s) s = filter.apply(evidence, &disparity, &confidence, &statistics);
  StereoGeometry geometry;
  if (s) s = stereoGeometryFromCameraInfo(left_info, right_info, left_grey.size(), left_grey.size(), &geometry);
  DisparityRange range{evidence.min_disparity, evidence.disparity_range, evidence.subpixel};
  std_msgs::Header header = left_info.header;
  header.stamp = stamp;
  if (s) s = toDisparityImage(disparity, geometry, range, header, &expected);
  if (!s) *problem = s.message();
  return expected;
}

// Pixels of two 32FC1 images that differ (NaN equals NaN); -1 if the layouts differ.
inline long differingPixels(const sensor_msgs::Image& a, const sensor_msgs::Image& b) {
  if (a.encoding != "32FC1" || a.encoding != b.encoding || a.width != b.width || a.height != b.height ||
      a.step != b.step || a.data.size() != b.data.size())
    return -1;
  long differing = 0;
  for (size_t i = 0; i + 4 <= a.data.size(); i += 4) {
    float x, y;
    std::memcpy(&x, &a.data[i], 4);
    std::memcpy(&y, &b.data[i], 4);
    differing += !(x == y || (std::isnan(x) && std::isnan(y)));
  }
  return differing;
}

// "" if `actual` is the disparity message `expected` is (image, f, T, range, precision,
// valid window); else what differs.
inline std::string compareDisparity(const stereo_msgs::DisparityImage& actual, const stereo_msgs::DisparityImage& expected) {
  const long differing = differingPixels(actual.image, expected.image);
  if (differing != 0) return differing < 0 ? "the image layouts differ" : std::to_string(differing) + " pixels differ";
  if (actual.f != expected.f || actual.T != expected.T) return "f or T differ";
  if (actual.min_disparity != expected.min_disparity || actual.max_disparity != expected.max_disparity ||
      actual.delta_d != expected.delta_d)
    return "the range or precision differ";
  const auto &a = actual.valid_window, &e = expected.valid_window;
  if (a.x_offset != e.x_offset || a.y_offset != e.y_offset || a.width != e.width || a.height != e.height)
    return "valid_window differs";
  return "";
}

}  // namespace testing_support
}  // namespace embedded_stereo
