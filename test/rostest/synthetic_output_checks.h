// Checks of the pipeline's outputs for one frame of the synthetic scene against its ground
// truth, for the rostest nodes. Each returns measured figures and, in `problem`, the first
// violation of the message's format (empty if none); the thresholds are the test's business.
// Message contents are parsed here independently of the package's conversions.
#pragma once

#include <sensor_msgs/Image.h>
#include <sensor_msgs/PointCloud2.h>
#include <stereo_msgs/DisparityImage.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <opencv2/core.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "../support/synthetic_scene.h"

namespace embedded_stereo {
namespace testing_support {

// A CV_32FC1 view of a 32FC1 image message, or an empty Mat (and `problem`) if it is not one
// of the expected size.
inline cv::Mat viewFloatImage(const sensor_msgs::Image& image, const cv::Size& size,
                              const std::string& what, std::string* problem) {
  std::ostringstream why;
  if (image.encoding != "32FC1")
    why << what << " encoding '" << image.encoding << "', not 32FC1";
  else if (static_cast<int>(image.width) != size.width ||
           static_cast<int>(image.height) != size.height)
    why << what << " is " << image.width << "x" << image.height << ", not " << size.width << "x"
        << size.height;
  else if (image.step < image.width * 4 ||
           image.data.size() < static_cast<size_t>(image.step) * image.height)
    why << what << " step " << image.step << " / data size " << image.data.size() << " too small";
  else if (image.is_bigendian)
    why << what << " is big-endian";
  if (!why.str().empty()) {
    *problem = why.str();
    return cv::Mat();
  }
  return cv::Mat(size, CV_32F, const_cast<uint8_t*>(image.data.data()), image.step);
}

inline double median(std::vector<double> v) {
  if (v.empty()) return NAN;
  std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
  return v[v.size() / 2];
}

// Disparity against the true geometric disparity f T / Z on the evaluation mask.
struct DisparityFigures {
  int evaluated = 0;          // mask pixels
  int valid = 0;              // mask pixels with a disparity
  int within_one_pixel = 0;   // valid mask pixels with |d - d_true| <= 1
  double mean_abs_error = 0;  // over valid mask pixels, pixels
  std::string problem;
  double density() const { return evaluated ? double(valid) / evaluated : 0.0; }
  double withinOne() const { return valid ? double(within_one_pixel) / valid : 0.0; }
};

inline DisparityFigures checkDisparity(const stereo_msgs::DisparityImage& msg,
                                       const SyntheticStereoPair& truth, const cv::Mat& mask,
                                       const SyntheticRig& rig, const std::string& left_frame) {
  DisparityFigures f;
  const cv::Mat d = viewFloatImage(msg.image, truth.depth.size(), "disparity image", &f.problem);
  if (d.empty()) return f;
  std::ostringstream why;
  if (std::abs(msg.f - rig.fx) > 1e-6 * rig.fx)
    why << "f = " << msg.f << ", not " << rig.fx;
  else if (std::abs(msg.T - rig.baseline) > 1e-6 * rig.baseline)
    why << "T = " << msg.T << ", not " << rig.baseline;
  else if (msg.header.frame_id != left_frame)
    why << "frame_id '" << msg.header.frame_id << "', not the left camera's '" << left_frame << "'";
  else if (!(msg.delta_d > 0.0f && msg.delta_d <= 1.0f))
    why << "delta_d = " << msg.delta_d;
  int x_lo = d.cols, x_hi = -1, y_lo = d.rows, y_hi = -1;
  double abs_error = 0;
  for (int v = 0; v < d.rows; ++v) {
    for (int u = 0; u < d.cols; ++u) {
      const float value = d.at<float>(v, u);
      if (std::isinf(value) && why.str().empty()) why << "inf disparity at " << u << "," << v;
      if (!std::isfinite(value)) {
        f.evaluated += mask.at<uchar>(v, u) != 0;
        continue;
      }
      x_lo = std::min(x_lo, u), x_hi = std::max(x_hi, u), y_lo = std::min(y_lo, v),
      y_hi = std::max(y_hi, v);
      if ((value < msg.min_disparity || value > msg.max_disparity) && why.str().empty())
        why << "disparity " << value << " at " << u << "," << v << " outside [" << msg.min_disparity
            << ", " << msg.max_disparity << "]";
      if (!mask.at<uchar>(v, u)) continue;
      ++f.evaluated;
      ++f.valid;
      const double err = std::abs(value - truth.geometric_disparity.at<float>(v, u));
      abs_error += err;
      f.within_one_pixel += err <= 1.0;
    }
  }
  const auto& w = msg.valid_window;
  if (why.str().empty() && x_hi >= 0 &&
      (static_cast<int>(w.x_offset) != x_lo || static_cast<int>(w.y_offset) != y_lo ||
       static_cast<int>(w.width) != x_hi - x_lo + 1 ||
       static_cast<int>(w.height) != y_hi - y_lo + 1))
    why << "valid_window " << w.x_offset << "," << w.y_offset << " " << w.width << "x" << w.height
        << " is not the valid pixels' bounding box " << x_lo << "," << y_lo << " "
        << x_hi - x_lo + 1 << "x" << y_hi - y_lo + 1;
  f.mean_abs_error = f.valid ? abs_error / f.valid : NAN;
  f.problem = why.str();
  return f;
}

// Depth image against f T / d of the disparity of the same frame, and against the truth.
struct DepthFigures {
  int compared = 0;                        // pixels with a valid disparity
  int mismatched = 0;                      // of those, |depth - fT/d| > 1e-4 relative
  int not_nan_where_invalid = 0;           // pixels without disparity whose depth is not NaN
  double median_rel_error_vs_truth = NAN;  // over mask pixels with depth
  std::string problem;
};

inline DepthFigures checkDepth(const sensor_msgs::Image& depth_msg,
                               const stereo_msgs::DisparityImage& disparity_msg,
                               const SyntheticStereoPair& truth, const cv::Mat& mask,
                               const std::string& left_frame) {
  DepthFigures f;
  const cv::Mat z = viewFloatImage(depth_msg, truth.depth.size(), "depth", &f.problem);
  const cv::Mat d =
      viewFloatImage(disparity_msg.image, truth.depth.size(), "disparity", &f.problem);
  if (z.empty() || d.empty()) return f;
  if (depth_msg.header.frame_id != left_frame)
    f.problem = "depth frame_id '" + depth_msg.header.frame_id + "', not '" + left_frame + "'";
  const double fT = double(disparity_msg.f) * disparity_msg.T;
  std::vector<double> rel;
  for (int v = 0; v < z.rows; ++v) {
    for (int u = 0; u < z.cols; ++u) {
      const float dv = d.at<float>(v, u), zv = z.at<float>(v, u);
      if (!(std::isfinite(dv) && dv > 0.0f)) {
        f.not_nan_where_invalid += !std::isnan(zv);
        continue;
      }
      ++f.compared;
      const double expected = fT / dv;
      f.mismatched += !(std::abs(zv - expected) <= 1e-4 * expected);
      if (mask.at<uchar>(v, u)) {
        const double true_z = truth.depth.at<float>(v, u);
        rel.push_back(std::abs(zv - true_z) / true_z);
      }
    }
  }
  f.median_rel_error_vs_truth = median(rel);
  return f;
}

// Organized point cloud against the true depth and the left colours.
struct CloudFigures {
  int evaluated = 0;           // mask pixels with a finite point
  int within_one_percent = 0;  // of those, |z - Z| <= 1 % Z
  double median_rel_z_error = NAN;
  int bad_xy = 0;             // finite points with x / z or y / z off the pixel's ray by > 1e-3
  int bad_colour = 0;         // finite points whose rgb is not the left pixel's
  int finite = 0;             // finite points in the whole cloud
  int validity_mismatch = 0;  // pixels where "finite point" != "valid positive disparity"
  std::string problem;
};

inline CloudFigures checkCloud(const sensor_msgs::PointCloud2& cloud,
                               const stereo_msgs::DisparityImage& disparity_msg,
                               const SyntheticStereoPair& truth, const cv::Mat& mask,
                               const SyntheticRig& rig, const std::string& left_frame) {
  CloudFigures f;
  const cv::Size size = truth.depth.size();
  int offset[4] = {-1, -1, -1, -1};
  const char* names[4] = {"x", "y", "z", "rgb"};
  for (const auto& field : cloud.fields)
    for (int k = 0; k < 4; ++k)
      if (field.name == names[k] && field.datatype == sensor_msgs::PointField::FLOAT32 &&
          field.count == 1)
        offset[k] = static_cast<int>(field.offset);
  std::ostringstream why;
  if (static_cast<int>(cloud.width) != size.width || static_cast<int>(cloud.height) != size.height)
    why << "cloud is " << cloud.width << "x" << cloud.height << ", not organized " << size.width
        << "x" << size.height;
  else if (std::count(offset, offset + 4, -1) > 0)
    why << "cloud lacks float32 fields x, y, z, rgb";
  else if (cloud.is_bigendian || cloud.row_step < cloud.width * cloud.point_step ||
           cloud.data.size() < static_cast<size_t>(cloud.row_step) * cloud.height)
    why << "cloud row_step " << cloud.row_step << " / data size " << cloud.data.size()
        << " inconsistent";
  else if (cloud.header.frame_id != left_frame)
    why << "cloud frame_id '" << cloud.header.frame_id << "', not '" << left_frame << "'";
  const cv::Mat d = viewFloatImage(disparity_msg.image, size, "disparity", &f.problem);
  if (!why.str().empty() || d.empty()) {
    if (!why.str().empty()) f.problem = why.str();
    return f;
  }
  std::vector<double> rel;
  for (int v = 0; v < size.height; ++v) {
    for (int u = 0; u < size.width; ++u) {
      const uint8_t* p = &cloud.data[v * cloud.row_step + u * cloud.point_step];
      float xyz[3], rgb;
      for (int k = 0; k < 3; ++k) std::memcpy(&xyz[k], p + offset[k], 4);
      std::memcpy(&rgb, p + offset[3], 4);
      const bool finite = std::isfinite(xyz[0]) && std::isfinite(xyz[1]) && std::isfinite(xyz[2]);
      const float dv = d.at<float>(v, u);
      f.validity_mismatch += finite != (std::isfinite(dv) && dv > 0.0f);
      if (!finite) continue;
      ++f.finite;
      uint32_t packed;
      std::memcpy(&packed, &rgb, 4);
      const cv::Vec3b c = truth.left.at<cv::Vec3b>(v, u);
      f.bad_colour += packed != ((uint32_t(c[0]) << 16) | (uint32_t(c[1]) << 8) | c[2]);
      f.bad_xy += std::abs(xyz[0] / xyz[2] - (u - rig.cx_left) / rig.fx) > 1e-3 ||
                  std::abs(xyz[1] / xyz[2] - (v - rig.cy) / rig.fx) > 1e-3;
      if (!mask.at<uchar>(v, u)) continue;
      ++f.evaluated;
      const double true_z = truth.depth.at<float>(v, u);
      const double e = std::abs(xyz[2] - true_z) / true_z;
      rel.push_back(e);
      f.within_one_percent += e <= 0.01;
    }
  }
  f.median_rel_z_error = median(rel);
  return f;
}

}  // namespace testing_support
}  // namespace embedded_stereo
