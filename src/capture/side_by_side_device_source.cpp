#include "embedded_stereo/capture/side_by_side_device_source.h"

#include "embedded_stereo/capture/side_by_side_split.h"
#include "embedded_stereo/capture/v4l2_stereo_source.h"

namespace embedded_stereo {

SideBySideDeviceSource::SideBySideDeviceSource(const StereoSourceOptions& options) : options_(options) {
  PixelFormat format = PixelFormat::kYuyv;
  int bayer = 0;
  parsePixelFormat(options.pixel_format, &format);
  if (format == PixelFormat::kBayer) parseBayerPattern(options.bayer_pattern, &bayer);
  decoder_.configure(format, options.width, options.height, bayer);
}

Status SideBySideDeviceSource::open() {
  Status status = device_.open(deviceSettingsOf(options_, options_.device, options_.width));
  if (status) statistics_ = StereoSourceStatistics();
  return status;
}

Status SideBySideDeviceSource::grab(double timeout_s, StereoFrame* frame) {
  V4l2Buffer buffer;
  Status status = device_.dequeue(timeout_s, &buffer);
  if (!status) return status;
  cv::Mat whole;
  status = decoder_.decode(buffer.data, buffer.bytes, buffer.bytes_per_line, &whole, &frame->encoding);
  Status requeued = device_.requeue(buffer);
  if (!requeued) return requeued;
  if (status) status = splitSideBySide(whole, &frame->left, &frame->right);
  if (!status) {
    ++statistics_.decode_errors;
    return Status::Error(describe() + ": " + status.message());
  }
  frame->left_stamp_ns = frame->right_stamp_ns = buffer.stamp_ns;
  frame->sequence = statistics_.delivered++;
  return Status::Ok();
}

}  // namespace embedded_stereo
