#include "embedded_stereo/ros/depth_conversion.h"

#include <cmath>

#include "embedded_stereo/core/disparity.h"

namespace embedded_stereo {

Status parseDepthEncoding(const std::string& name, DepthEncoding* out) {
  if (name == "32FC1") {
    *out = DepthEncoding::kMetres32F;
  } else if (name == "16UC1") {
    *out = DepthEncoding::kMillimetres16U;
  } else {
    return Status::Error("unknown depth encoding '" + name +
                         "': use 32FC1 (metres) or 16UC1 (millimetres)");
  }
  return Status::Ok();
}

const char* toString(DepthEncoding encoding) {
  return encoding == DepthEncoding::kMetres32F ? "32FC1" : "16UC1";
}

Status toDepthImage(const cv::Mat& geometric_disparity, const StereoGeometry& geometry,
                    DepthEncoding encoding, const std_msgs::Header& header,
                    sensor_msgs::Image* depth) {
  if (geometric_disparity.type() != CV_32FC1) {
    return Status::Error("disparity for depth is not CV_32FC1");
  }
  if (geometric_disparity.size() != geometry.size) {
    return Status::Error("disparity is " + std::to_string(geometric_disparity.cols) + "x" +
                         std::to_string(geometric_disparity.rows) +
                         " but the camera_info is " + std::to_string(geometry.size.width) +
                         "x" + std::to_string(geometry.size.height));
  }
  const bool metres = encoding == DepthEncoding::kMetres32F;
  const size_t element = metres ? sizeof(float) : sizeof(uint16_t);
  depth->header = header;
  depth->encoding = toString(encoding);
  depth->is_bigendian = 0;
  depth->height = static_cast<uint32_t>(geometric_disparity.rows);
  depth->width = static_cast<uint32_t>(geometric_disparity.cols);
  depth->step = static_cast<uint32_t>(geometric_disparity.cols * element);
  depth->data.resize(static_cast<size_t>(depth->step) * depth->height);
  for (int y = 0; y < geometric_disparity.rows; ++y) {
    const float* d = geometric_disparity.ptr<float>(y);
    uint8_t* row = depth->data.data() + static_cast<size_t>(y) * depth->step;
    if (metres) {
      float* out = reinterpret_cast<float*>(row);
      for (int x = 0; x < geometric_disparity.cols; ++x) {
        out[x] = depthFromDisparity(d[x], geometry.fx, geometry.baseline);
      }
    } else {
      uint16_t* out = reinterpret_cast<uint16_t*>(row);
      for (int x = 0; x < geometric_disparity.cols; ++x) {
        const float z = depthFromDisparity(d[x], geometry.fx, geometry.baseline);
        const double mm = std::round(static_cast<double>(z) * 1000.0);
        out[x] = (mm >= 1.0 && mm <= 65535.0) ? static_cast<uint16_t>(mm) : 0;
      }
    }
  }
  return Status::Ok();
}

void toDepthCameraInfo(const sensor_msgs::CameraInfo& left_info, const std_msgs::Header& header,
                       uint32_t width, uint32_t height, sensor_msgs::CameraInfo* depth_info) {
  *depth_info = left_info;
  depth_info->header = header;
  depth_info->width = width;
  depth_info->height = height;
  depth_info->distortion_model = "plumb_bob";
  depth_info->D.assign(5, 0.0);
  for (int row = 0; row < 3; ++row) {
    for (int col = 0; col < 3; ++col) {
      depth_info->K[3 * row + col] = left_info.P[4 * row + col];
      depth_info->R[3 * row + col] = row == col ? 1.0 : 0.0;
    }
  }
}

}  // namespace embedded_stereo
