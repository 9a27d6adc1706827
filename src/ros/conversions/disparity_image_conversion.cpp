#include "embedded_stereo/ros/disparity_image_conversion.h"

#include <algorithm>

#include "embedded_stereo/core/disparity.h"
#include "embedded_stereo/ros/image_conversion.h"

namespace embedded_stereo {

Status toDisparityImage(const cv::Mat& pixel_disparity, const StereoGeometry& geometry,
                        const DisparityRange& range, const std_msgs::Header& header,
                        stereo_msgs::DisparityImage* message) {
  if (pixel_disparity.type() != CV_32FC1) {
    return Status::Error("disparity to publish is not CV_32FC1");
  }
  if (pixel_disparity.size() != geometry.size) {
    return Status::Error("disparity is " + std::to_string(pixel_disparity.cols) + "x" +
                         std::to_string(pixel_disparity.rows) + " but the camera_info is " +
                         std::to_string(geometry.size.width) + "x" +
                         std::to_string(geometry.size.height));
  }
  message->header = header;
  sensor_msgs::Image& image = message->image;
  image.header = header;
  image.encoding = "32FC1";
  image.is_bigendian = 0;
  image.height = static_cast<uint32_t>(pixel_disparity.rows);
  image.width = static_cast<uint32_t>(pixel_disparity.cols);
  image.step = static_cast<uint32_t>(pixel_disparity.cols * sizeof(float));
  image.data.resize(static_cast<size_t>(image.step) * image.height);

  int x_min = pixel_disparity.cols, x_max = -1, y_min = pixel_disparity.rows, y_max = -1;
  for (int y = 0; y < pixel_disparity.rows; ++y) {
    const float* in = pixel_disparity.ptr<float>(y);
    float* out = reinterpret_cast<float*>(image.data.data() + static_cast<size_t>(y) * image.step);
    int row_first = -1, row_last = -1;
    for (int x = 0; x < pixel_disparity.cols; ++x) {
      if (isValidDisparity(in[x])) {
        out[x] = toGeometricDisparity(in[x], geometry.cx_left, geometry.cx_right);
        if (row_first < 0) row_first = x;
        row_last = x;
      } else {
        out[x] = kInvalidDisparity;
      }
    }
    if (row_first >= 0) {
      x_min = std::min(x_min, row_first);
      x_max = std::max(x_max, row_last);
      y_min = std::min(y_min, y);
      y_max = y;
    }
  }
  message->valid_window = sensor_msgs::RegionOfInterest();
  if (x_max >= 0) {
    message->valid_window.x_offset = static_cast<uint32_t>(x_min);
    message->valid_window.y_offset = static_cast<uint32_t>(y_min);
    message->valid_window.width = static_cast<uint32_t>(x_max - x_min + 1);
    message->valid_window.height = static_cast<uint32_t>(y_max - y_min + 1);
  }
  message->f = static_cast<float>(geometry.fx);
  message->T = static_cast<float>(geometry.baseline);
  message->min_disparity = toGeometricDisparity(static_cast<float>(range.min_disparity),
                                                geometry.cx_left, geometry.cx_right);
  message->max_disparity = toGeometricDisparity(
      static_cast<float>(range.min_disparity + range.disparity_range - 1), geometry.cx_left,
      geometry.cx_right);
  message->delta_d = range.subpixel ? 1.0f / kSubpixelScale : 1.0f;
  return Status::Ok();
}

Status viewDisparityImage(const stereo_msgs::DisparityImage& message, cv::Mat* disparity) {
  return viewImageAs(message.image, "32FC1", CV_32FC1, false, "disparity image", disparity);
}

}  // namespace embedded_stereo
