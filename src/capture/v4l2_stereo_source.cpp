#include "embedded_stereo/capture/v4l2_stereo_source.h"

#include "embedded_stereo/capture/capture_clock.h"

namespace embedded_stereo {

V4l2DeviceSettings deviceSettingsOf(const StereoSourceOptions& options, const std::string& path, int width) {
  V4l2DeviceSettings s;
  s.path = path;
  s.width = width;
  s.height = options.height;
  s.rate = options.rate;
  parsePixelFormat(options.pixel_format, &s.format);  // validated by validateStereoSourceOptions()
  s.bayer_pattern = options.bayer_pattern;
  s.buffers = options.buffers;
  return s;
}

V4l2StereoSource::V4l2StereoSource(const StereoSourceOptions& options)
    : options_(options), timing_(int64_t(options.max_skew * 1e9)) {
  PixelFormat format = PixelFormat::kYuyv;
  int bayer = 0;
  parsePixelFormat(options.pixel_format, &format);
  if (format == PixelFormat::kBayer) parseBayerPattern(options.bayer_pattern, &bayer);
  left_decoder_.configure(format, options.width, options.height, bayer);
  right_decoder_.configure(format, options.width, options.height, bayer);
}

Status V4l2StereoSource::open() {
  close();
  Status status = left_.open(deviceSettingsOf(options_, options_.left_device, options_.width));
  if (!status) return Status::Error("left camera: " + status.message());
  status = right_.open(deviceSettingsOf(options_, options_.right_device, options_.width));
  if (!status) {
    left_.close();
    return Status::Error("right camera: " + status.message());
  }
  timing_.reset();
  return Status::Ok();
}

Status V4l2StereoSource::grab(double timeout_s, StereoFrame* frame) {
  if (!left_.isOpen() || !right_.isOpen()) return Status::Error(describe() + " is not open");
  const int64_t deadline = monotonicTimeNowNs() + int64_t(timeout_s * 1e9);
  auto remaining = [deadline] {
    const double s = double(deadline - monotonicTimeNowNs()) * 1e-9;
    return s > 0 ? s : 0.0;
  };
  std::string last_problem;
  for (;;) {
    V4l2Buffer left, right;
    Status status = left_.dequeue(remaining(), &left);
    if (!status) return Status::Error("left camera: " + status.message() + last_problem);
    status = right_.dequeue(remaining(), &right);
    if (!status) {
      left_.requeue(left);
      return Status::Error("right camera: " + status.message() + last_problem);
    }
    // Re-align: keep the newer frame, grab the older side again.
    for (;;) {
      const StereoPairTiming::Decision decision = timing_.judge(left.stamp_ns, right.stamp_ns);
      if (decision == StereoPairTiming::Decision::kDeliver) break;
      timing_.countDropped();
      V4l2Device& device = decision == StereoPairTiming::Decision::kRegrabLeft ? left_ : right_;
      V4l2Buffer& buffer = decision == StereoPairTiming::Decision::kRegrabLeft ? left : right;
      device.requeue(buffer);
      status = device.dequeue(remaining(), &buffer);
      if (!status) {
        (&device == &left_ ? right_ : left_).requeue(&device == &left_ ? right : left);
        return Status::Error(std::string(&device == &left_ ? "left" : "right") + " camera: " +
                             status.message() + " (re-grabbing after a pair beyond max_skew)");
      }
    }
    // Both frames are held: now decode (the stamps are the drivers', not the decode time).
    std::string left_encoding, right_encoding;
    status = left_decoder_.decode(left.data, left.bytes, left.bytes_per_line, &frame->left, &left_encoding);
    if (status) {
      status = right_decoder_.decode(right.data, right.bytes, right.bytes_per_line, &frame->right, &right_encoding);
      if (!status) status = Status::Error("right camera: " + status.message());
    } else {
      status = Status::Error("left camera: " + status.message());
    }
    Status requeued = left_.requeue(left);
    Status requeued_right = right_.requeue(right);
    if (!requeued) return Status::Error("left camera: " + requeued.message());
    if (!requeued_right) return Status::Error("right camera: " + requeued_right.message());
    if (status) {
      timing_.countDelivered(left.stamp_ns, right.stamp_ns);
      frame->encoding = left_encoding;
      frame->left_stamp_ns = left.stamp_ns;
      frame->right_stamp_ns = right.stamp_ns;
      frame->sequence = timing_.statistics().delivered - 1;
      return Status::Ok();
    }
    timing_.countDecodeError();
    last_problem = " (after a frame that could not be decoded: " + status.message() + ")";
    if (remaining() <= 0) return Status::Error(describe() + ": " + status.message());
  }
}

void V4l2StereoSource::close() {
  left_.close();
  right_.close();
}

std::string V4l2StereoSource::describe() const {
  return "v4l2 " + options_.left_device + " + " + options_.right_device;
}

}  // namespace embedded_stereo
