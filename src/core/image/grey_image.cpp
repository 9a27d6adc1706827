#include "embedded_stereo/core/grey_image.h"

#include <opencv2/imgproc.hpp>

namespace embedded_stereo {

namespace {
constexpr PixelEncoding kAll[] = {PixelEncoding::kMono8, PixelEncoding::kMono16,
                                  PixelEncoding::kRgb8,  PixelEncoding::kBgr8,
                                  PixelEncoding::kRgba8, PixelEncoding::kBgra8};
}

const char* toString(PixelEncoding e) {
  switch (e) {
    case PixelEncoding::kMono8: return "mono8";
    case PixelEncoding::kMono16: return "mono16";
    case PixelEncoding::kRgb8: return "rgb8";
    case PixelEncoding::kBgr8: return "bgr8";
    case PixelEncoding::kRgba8: return "rgba8";
    case PixelEncoding::kBgra8: return "bgra8";
  }
  return "?";
}

Status parseEncoding(const std::string& name, PixelEncoding* out) {
  for (PixelEncoding e : kAll) {
    if (name == toString(e)) {
      *out = e;
      return Status::Ok();
    }
  }
  return Status::Error("image encoding '" + name +
                       "' is not supported; use mono8, mono16, rgb8, bgr8, rgba8 or bgra8");
}

int cvType(PixelEncoding e) {
  switch (e) {
    case PixelEncoding::kMono8: return CV_8UC1;
    case PixelEncoding::kMono16: return CV_16UC1;
    case PixelEncoding::kRgb8:
    case PixelEncoding::kBgr8: return CV_8UC3;
    case PixelEncoding::kRgba8:
    case PixelEncoding::kBgra8: return CV_8UC4;
  }
  return -1;
}

Status toGrey(const cv::Mat& image, PixelEncoding encoding, cv::Mat* buffer, cv::Mat* grey) {
  if (image.empty()) return Status::Error("image is empty");
  if (image.type() != cvType(encoding)) {
    return Status::Error(std::string("image data does not match its encoding ") +
                         toString(encoding));
  }
  if (encoding == PixelEncoding::kMono8 || encoding == PixelEncoding::kMono16) {
    *grey = image;  // a header: `buffer` is left alone
    return Status::Ok();
  }
  const cv::Mat input = image;                      // keeps the input if `grey` aliases it
  if (buffer->data == input.data) buffer->release();  // never convert into the input
  switch (encoding) {
    case PixelEncoding::kRgb8: cv::cvtColor(input, *buffer, cv::COLOR_RGB2GRAY); break;
    case PixelEncoding::kBgr8: cv::cvtColor(input, *buffer, cv::COLOR_BGR2GRAY); break;
    case PixelEncoding::kRgba8: cv::cvtColor(input, *buffer, cv::COLOR_RGBA2GRAY); break;
    case PixelEncoding::kBgra8: cv::cvtColor(input, *buffer, cv::COLOR_BGRA2GRAY); break;
    case PixelEncoding::kMono8:
    case PixelEncoding::kMono16: break;
  }
  *grey = *buffer;
  return Status::Ok();
}

}  // namespace embedded_stereo
