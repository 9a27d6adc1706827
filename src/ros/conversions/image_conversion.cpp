#include "embedded_stereo/ros/image_conversion.h"

#include <cstring>

namespace embedded_stereo {
namespace {

bool hostIsBigEndian() {
  const uint16_t one = 1;
  uint8_t first;
  std::memcpy(&first, &one, 1);
  return first == 0;
}

// Checks the layout of `image` for elements of `cv_type` and makes the header.
Status makeView(const sensor_msgs::Image& image, int cv_type, const std::string& what,
                cv::Mat* view) {
  const size_t element = CV_ELEM_SIZE(cv_type);
  const size_t row_bytes = static_cast<size_t>(image.width) * element;
  if (image.width == 0 || image.height == 0) {
    return Status::Error(what + " is empty (" + std::to_string(image.width) + "x" +
                         std::to_string(image.height) + ")");
  }
  if (image.step < row_bytes) {
    return Status::Error(what + " has step " + std::to_string(image.step) + " < width * " +
                         std::to_string(element) + " bytes");
  }
  if (image.step % CV_ELEM_SIZE1(cv_type) != 0) {
    return Status::Error(what + " has step " + std::to_string(image.step) +
                         " that is not a multiple of its channel size");
  }
  if (image.data.size() < static_cast<size_t>(image.step) * image.height) {
    return Status::Error(what + " has " + std::to_string(image.data.size()) +
                         " bytes of data, less than step * height = " +
                         std::to_string(static_cast<size_t>(image.step) * image.height));
  }
  if (element > 1 && (image.is_bigendian != 0) != hostIsBigEndian()) {
    return Status::Error(what + " has a byte order different from this machine's");
  }
  *view = cv::Mat(static_cast<int>(image.height), static_cast<int>(image.width), cv_type,
                  const_cast<uint8_t*>(image.data.data()), image.step);
  return Status::Ok();
}

}  // namespace

Status checkImageSize(uint64_t width, uint64_t height, int64_t max_pixels, const std::string& what) {
  const uint64_t pixels = width * height;  // both < 2^32: no overflow
  if (max_pixels > 0 && pixels <= static_cast<uint64_t>(max_pixels)) return Status::Ok();
  return Status::Error(what + " is " + std::to_string(width) + "x" + std::to_string(height) + " = " +
                       std::to_string(pixels) + " pixels, more than max_image_pixels " +
                       std::to_string(max_pixels) + " (raise the parameter to accept such frames)");
}

Status pixelEncodingFromName(const std::string& encoding, PixelEncoding* out) {
  return parseEncoding(encoding, out);
}

Status viewImage(const sensor_msgs::Image& image, cv::Mat* view, PixelEncoding* encoding) {
  PixelEncoding parsed;
  Status status = pixelEncodingFromName(image.encoding, &parsed);
  if (!status) return status;
  status = makeView(image, cvType(parsed), "image (" + image.encoding + ")", view);
  if (!status) return status;
  *encoding = parsed;
  return Status::Ok();
}

Status viewImageAs(const sensor_msgs::Image& image, const std::string& encoding, int cv_type,
                   bool allow_empty, const std::string& what, cv::Mat* view) {
  if (allow_empty && (image.width == 0 || image.height == 0)) {
    *view = cv::Mat();
    return Status::Ok();
  }
  if (image.encoding != encoding) {
    return Status::Error(what + " has encoding '" + image.encoding + "', expected '" +
                         encoding + "'");
  }
  return makeView(image, cv_type, what, view);
}

cv::Mat imageMessageView(int rows, int cols, int cv_type, const std::string& encoding,
                         const std_msgs::Header& header, sensor_msgs::Image* image) {
  image->header = header;
  image->encoding = encoding;
  image->is_bigendian = hostIsBigEndian() ? 1 : 0;
  image->height = static_cast<uint32_t>(rows);
  image->width = static_cast<uint32_t>(cols);
  const size_t row_bytes = static_cast<size_t>(cols) * CV_ELEM_SIZE(cv_type);
  image->step = static_cast<uint32_t>(row_bytes);
  image->data.resize(row_bytes * rows);
  if (rows == 0 || cols == 0) return cv::Mat();
  return cv::Mat(rows, cols, cv_type, image->data.data(), row_bytes);
}

void toImageMessage(const cv::Mat& mat, const std::string& encoding,
                    const std_msgs::Header& header, sensor_msgs::Image* image) {
  cv::Mat view = imageMessageView(mat.rows, mat.cols, mat.type(), encoding, header, image);
  if (!view.empty()) mat.copyTo(view);
}

}  // namespace embedded_stereo
