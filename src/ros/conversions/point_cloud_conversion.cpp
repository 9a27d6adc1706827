#include "embedded_stereo/ros/point_cloud_conversion.h"

#include <cstring>
#include <limits>
#include <vector>

#include <sensor_msgs/PointField.h>

#include "embedded_stereo/core/disparity.h"

namespace embedded_stereo {
namespace {

constexpr uint32_t kPointStep = 4 * sizeof(float);

sensor_msgs::PointField floatField(const char* name, uint32_t offset) {
  sensor_msgs::PointField field;
  field.name = name;
  field.offset = offset;
  field.datatype = sensor_msgs::PointField::FLOAT32;
  field.count = 1;
  return field;
}

// rgb packed as rviz reads it: the bytes of uint32 0x00RRGGBB stored as a float.
float packRgb(uint8_t r, uint8_t g, uint8_t b) {
  const uint32_t packed = (static_cast<uint32_t>(r) << 16) | (static_cast<uint32_t>(g) << 8) | b;
  float value;
  std::memcpy(&value, &packed, sizeof(value));
  return value;
}

// Colour of pixel x of a row of `colour` in `encoding`.
float rowColour(const cv::Mat& colour, PixelEncoding encoding, int y, int x) {
  switch (encoding) {
    case PixelEncoding::kMono8: {
      const uint8_t v = colour.ptr<uint8_t>(y)[x];
      return packRgb(v, v, v);
    }
    case PixelEncoding::kMono16: {
      const uint8_t v = static_cast<uint8_t>(colour.ptr<uint16_t>(y)[x] >> 8);
      return packRgb(v, v, v);
    }
    case PixelEncoding::kRgb8: {
      const uint8_t* p = colour.ptr<uint8_t>(y) + 3 * x;
      return packRgb(p[0], p[1], p[2]);
    }
    case PixelEncoding::kBgr8: {
      const uint8_t* p = colour.ptr<uint8_t>(y) + 3 * x;
      return packRgb(p[2], p[1], p[0]);
    }
    case PixelEncoding::kRgba8: {
      const uint8_t* p = colour.ptr<uint8_t>(y) + 4 * x;
      return packRgb(p[0], p[1], p[2]);
    }
    case PixelEncoding::kBgra8: {
      const uint8_t* p = colour.ptr<uint8_t>(y) + 4 * x;
      return packRgb(p[2], p[1], p[0]);
    }
  }
  return packRgb(0, 0, 0);
}

}  // namespace

Status toPointCloud(const cv::Mat& geometric_disparity, const cv::Mat& colour,
                    PixelEncoding colour_encoding, const StereoGeometry& geometry,
                    const std_msgs::Header& header, sensor_msgs::PointCloud2* cloud) {
  if (geometric_disparity.type() != CV_32FC1) {
    return Status::Error("disparity for the point cloud is not CV_32FC1");
  }
  if (geometric_disparity.size() != geometry.size) {
    return Status::Error("disparity is " + std::to_string(geometric_disparity.cols) + "x" +
                         std::to_string(geometric_disparity.rows) +
                         " but the camera_info is " + std::to_string(geometry.size.width) +
                         "x" + std::to_string(geometry.size.height));
  }
  if (colour.size() != geometric_disparity.size()) {
    return Status::Error("colour image is " + std::to_string(colour.cols) + "x" +
                         std::to_string(colour.rows) + " but the disparity is " +
                         std::to_string(geometric_disparity.cols) + "x" +
                         std::to_string(geometric_disparity.rows));
  }
  if (colour.type() != cvType(colour_encoding)) {
    return Status::Error(std::string("colour image does not match its encoding ") +
                         toString(colour_encoding));
  }
  cloud->header = header;
  cloud->height = static_cast<uint32_t>(geometric_disparity.rows);
  cloud->width = static_cast<uint32_t>(geometric_disparity.cols);
  // (Assigned only when they differ: a reused cloud keeps its fields, and a frame allocates no
  // strings.)
  static const std::vector<sensor_msgs::PointField> kFields = {floatField("x", 0), floatField("y", 4),
                                                               floatField("z", 8), floatField("rgb", 12)};
  if (cloud->fields != kFields) cloud->fields = kFields;
  cloud->is_bigendian = false;
  cloud->point_step = kPointStep;
  cloud->row_step = kPointStep * cloud->width;
  cloud->is_dense = false;
  cloud->data.resize(static_cast<size_t>(cloud->row_step) * cloud->height);

  const float nan = std::numeric_limits<float>::quiet_NaN();
  const double inverse_fx = 1.0 / geometry.fx;
  const double inverse_fy = 1.0 / geometry.fy;
  for (int v = 0; v < geometric_disparity.rows; ++v) {
    const float* d = geometric_disparity.ptr<float>(v);
    float* point = reinterpret_cast<float*>(cloud->data.data() +
                                            static_cast<size_t>(v) * cloud->row_step);
    for (int u = 0; u < geometric_disparity.cols; ++u, point += 4) {
      const float z = depthFromDisparity(d[u], geometry.fx, geometry.baseline);
      if (std::isfinite(z)) {
        point[0] = static_cast<float>((u - geometry.cx_left) * z * inverse_fx);
        point[1] = static_cast<float>((v - geometry.cy_left) * z * inverse_fy);
        point[2] = z;
      } else {
        point[0] = point[1] = point[2] = nan;
      }
      point[3] = rowColour(colour, colour_encoding, v, u);
    }
  }
  return Status::Ok();
}

}  // namespace embedded_stereo
