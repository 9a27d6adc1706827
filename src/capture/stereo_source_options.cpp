#include "embedded_stereo/capture/stereo_source_options.h"

#include <cmath>

#include "embedded_stereo/capture/frame_decoder.h"

namespace embedded_stereo {
namespace {

Status checkDeviceSettings(const StereoSourceOptions& o) {
  if (o.width <= 0 || o.height <= 0) {
    return Status::Error("width " + std::to_string(o.width) + " and height " +
                         std::to_string(o.height) + " must be positive");
  }
  if (o.buffers < 2 || o.buffers > 32) {
    return Status::Error("buffers " + std::to_string(o.buffers) + " out of range 2..32");
  }
  PixelFormat format;
  Status status = parsePixelFormat(o.pixel_format, &format);
  if (!status) return status;
  int code;
  if (format == PixelFormat::kBayer) return parseBayerPattern(o.bayer_pattern, &code);
  return Status::Ok();
}

}  // namespace

Status validateStereoSourceOptions(const StereoSourceOptions& o) {
  if (!std::isfinite(o.rate) || o.rate < 0) {
    return Status::Error("rate " + std::to_string(o.rate) + " must be >= 0 (Hz; 0 = default / unpaced)");
  }
  if (o.source == "v4l2") {
    if (o.left_device.empty() || o.right_device.empty()) {
      return Status::Error("source v4l2 needs left_device and right_device");
    }
    if (o.left_device == o.right_device) {
      return Status::Error("left_device and right_device are both " + o.left_device +
                           " (for one device holding both views use source side_by_side)");
    }
    if (!std::isfinite(o.max_skew) || o.max_skew <= 0) {
      return Status::Error("max_skew " + std::to_string(o.max_skew) + " must be > 0 (seconds)");
    }
    return checkDeviceSettings(o);
  }
  if (o.source == "side_by_side") {
    if (o.device.empty()) return Status::Error("source side_by_side needs device");
    Status status = checkDeviceSettings(o);
    if (status && o.width % 2 != 0) {
      return Status::Error("side_by_side width " + std::to_string(o.width) +
                           " is odd: it holds two views of equal width");
    }
    return status;
  }
  if (o.source == "files") {
    if (!o.video.empty()) {
      if (!o.left_pattern.empty() || !o.right_pattern.empty()) {
        return Status::Error("source files: give either video or left_pattern and right_pattern, not both");
      }
      return Status::Ok();
    }
    if (o.left_pattern.empty() || o.right_pattern.empty()) {
      return Status::Error("source files needs left_pattern and right_pattern (globs or printf "
                           "patterns) or video (a side-by-side video file)");
    }
    if (o.start_index < 0) return Status::Error("start_index " + std::to_string(o.start_index) + " is negative");
    return Status::Ok();
  }
  if (o.source == "fpga") {
    // The FPGA's camera interfaces deliver grey frames only: pixel_format is not used.
    if (o.fpga_device.empty()) return Status::Error("source fpga needs fpga_device (shm:NAME, uio:/dev/uioN or model)");
    if (!std::isfinite(o.max_skew) || o.max_skew <= 0) {
      return Status::Error("max_skew " + std::to_string(o.max_skew) + " must be > 0 (seconds)");
    }
    if (o.width < 16 || o.width > 640 || o.height < 16 || o.height > 480) {
      return Status::Error("source fpga: width " + std::to_string(o.width) + " and height " +
                           std::to_string(o.height) + " must be within 16..640 x 16..480 (the camera "
                           "interfaces' limits)");
    }
    return Status::Ok();
  }
  return Status::Error("source '" + o.source + "' unknown: use v4l2, side_by_side, files or fpga");
}

}  // namespace embedded_stereo
