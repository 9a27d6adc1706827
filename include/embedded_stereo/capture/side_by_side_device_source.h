// The `side_by_side` source: one V4L2 device whose frames hold both views (left half | right
// half, as common USB stereo cameras). The frame is decoded once and split into two views of
// the decoded buffer (splitSideBySide, no copy); both views carry the buffer's timestamp.
#pragma once

#include <string>

#include "embedded_stereo/capture/frame_decoder.h"
#include "embedded_stereo/capture/stereo_source.h"
#include "embedded_stereo/capture/stereo_source_options.h"
#include "embedded_stereo/capture/v4l2_device.h"

namespace embedded_stereo {

class SideBySideDeviceSource : public StereoSource {
 public:
  // Uses device, width (of the whole frame), height, rate, pixel_format, bayer_pattern and
  // buffers of `options`.
  explicit SideBySideDeviceSource(const StereoSourceOptions& options);

  Status open() override;
  Status grab(double timeout_s, StereoFrame* frame) override;
  void close() override { device_.close(); }
  std::string describe() const override { return "side_by_side " + options_.device; }
  StereoSourceStatistics statistics() const override { return statistics_; }

 private:
  StereoSourceOptions options_;
  V4l2Device device_;
  FrameDecoder decoder_;
  StereoSourceStatistics statistics_;
};

}  // namespace embedded_stereo
