#include "embedded_stereo/capture/frame_decoder.h"

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

namespace embedded_stereo {

Status parsePixelFormat(const std::string& name, PixelFormat* format) {
  if (name == "grey" || name == "gray" || name == "mono8") {
    *format = PixelFormat::kGrey;
  } else if (name == "yuyv") {
    *format = PixelFormat::kYuyv;
  } else if (name == "mjpeg") {
    *format = PixelFormat::kMjpeg;
  } else if (name == "bayer") {
    *format = PixelFormat::kBayer;
  } else {
    return Status::Error("pixel_format '" + name + "' unknown: use grey, yuyv, mjpeg or bayer");
  }
  return Status::Ok();
}

Status parseBayerPattern(const std::string& name, int* cvt_code) {
  // OpenCV names a Bayer pattern by the second and third pixel of its second row (pixel (1,1)
  // onwards), so the sensor layout RGGB is OpenCV's "BG", and so on.
  if (name == "rggb") {
    *cvt_code = cv::COLOR_BayerBG2BGR;
  } else if (name == "bggr") {
    *cvt_code = cv::COLOR_BayerRG2BGR;
  } else if (name == "gbrg") {
    *cvt_code = cv::COLOR_BayerGR2BGR;
  } else if (name == "grbg") {
    *cvt_code = cv::COLOR_BayerGB2BGR;
  } else {
    return Status::Error("bayer_pattern '" + name + "' unknown: use rggb, bggr, gbrg or grbg");
  }
  return Status::Ok();
}

void FrameDecoder::configure(PixelFormat format, int width, int height, int bayer_cvt_code) {
  format_ = format;
  width_ = width;
  height_ = height;
  bayer_code_ = bayer_cvt_code;
}

Status FrameDecoder::decode(const uint8_t* data, size_t bytes, size_t bytes_per_line,
                            cv::Mat* image, std::string* encoding) {
  if (data == nullptr || bytes == 0) return Status::Error("empty frame");
  if (format_ == PixelFormat::kMjpeg) {
    // imdecode into a given Mat leaves it untouched when it cannot even read the header, so
    // the JPEG markers are checked first: start of image, and end of image (cameras may pad
    // the buffer with zeros after it).
    size_t end = bytes;
    while (end > 2 && data[end - 1] == 0) --end;
    if (bytes < 4 || data[0] != 0xFF || data[1] != 0xD8) {
      return Status::Error("MJPEG frame of " + std::to_string(bytes) + " bytes has no JPEG start marker");
    }
    if (data[end - 2] != 0xFF || data[end - 1] != 0xD9) {
      return Status::Error("MJPEG frame of " + std::to_string(bytes) + " bytes is truncated (no end marker)");
    }
    const cv::Mat buffer(1, int(bytes), CV_8U, const_cast<uint8_t*>(data));
    try {
      cv::imdecode(buffer, cv::IMREAD_COLOR, &output_);  // reuses output_ of the same size
    } catch (const cv::Exception& e) {
      return Status::Error(std::string("MJPEG frame could not be decoded: ") + e.what());
    }
    if (output_.empty()) return Status::Error("MJPEG frame could not be decoded (corrupt JPEG)");
    if (output_.cols != width_ || output_.rows != height_) {
      return Status::Error("MJPEG frame of " + std::to_string(output_.cols) + "x" +
                           std::to_string(output_.rows) + ", expected " + std::to_string(width_) +
                           "x" + std::to_string(height_));
    }
    *image = output_;
    *encoding = "bgr8";
    return Status::Ok();
  }
  const int bytes_per_pixel = format_ == PixelFormat::kYuyv ? 2 : 1;
  const size_t packed = size_t(width_) * bytes_per_pixel;
  const size_t step = bytes_per_line == 0 ? packed : bytes_per_line;
  if (step < packed || bytes < step * size_t(height_ - 1) + packed) {
    return Status::Error("frame of " + std::to_string(bytes) + " bytes is too short for " +
                         std::to_string(width_) + "x" + std::to_string(height_) + " pixels");
  }
  const cv::Mat raw(height_, width_, bytes_per_pixel == 2 ? CV_8UC2 : CV_8UC1,
                    const_cast<uint8_t*>(data), step);
  switch (format_) {
    case PixelFormat::kGrey:
      raw.copyTo(output_);
      *encoding = "mono8";
      break;
    case PixelFormat::kYuyv:
      cv::cvtColor(raw, output_, cv::COLOR_YUV2BGR_YUYV);
      *encoding = "bgr8";
      break;
    case PixelFormat::kBayer:
      cv::cvtColor(raw, output_, bayer_code_);
      *encoding = "bgr8";
      break;
    case PixelFormat::kMjpeg:
      break;
  }
  *image = output_;
  return Status::Ok();
}

}  // namespace embedded_stereo
