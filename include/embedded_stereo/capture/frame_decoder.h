// Decoding of raw camera frames (grey, YUYV 4:2:2, MJPEG, 8-bit Bayer) into mono8 or bgr8
// images, into a buffer the decoder owns and reuses from frame to frame.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>

#include <opencv2/core.hpp>

#include "embedded_stereo/core/status.h"

namespace embedded_stereo {

enum class PixelFormat { kGrey, kYuyv, kMjpeg, kBayer };

// "grey" (or "gray", "mono8"), "yuyv", "mjpeg", "bayer"; an error naming the accepted ones.
Status parsePixelFormat(const std::string& name, PixelFormat* format);
// Sensor layout "rggb", "bggr", "gbrg", "grbg" (first two pixels of the first two rows) to
// the cv::cvtColor code converting it to BGR.
Status parseBayerPattern(const std::string& name, int* cvt_code);

class FrameDecoder {
 public:
  // Frames of `width` x `height` pixels in `format`; `bayer_cvt_code` from parseBayerPattern()
  // (used by kBayer only).
  void configure(PixelFormat format, int width, int height, int bayer_cvt_code = 0);

  // Decodes the `bytes` bytes at `data` (rows `bytes_per_line` apart; 0 = packed) into
  // `image` (a view of the decoder's buffer, valid until the next decode) and its sensor_msgs
  // encoding: grey -> mono8, yuyv, mjpeg, bayer -> bgr8. An error for a short buffer, a
  // corrupt JPEG or a JPEG of another size. The input is not referenced after the call.
  Status decode(const uint8_t* data, size_t bytes, size_t bytes_per_line, cv::Mat* image,
                std::string* encoding);

 private:
  PixelFormat format_ = PixelFormat::kGrey;
  int width_ = 0, height_ = 0, bayer_code_ = 0;
  cv::Mat output_;
};

}  // namespace embedded_stereo
