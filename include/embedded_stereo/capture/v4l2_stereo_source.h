// The `v4l2` source: two V4L2 devices, one per view. Both frames are dequeued before either is
// decoded; the pair is stamped from the drivers' buffer timestamps and paired by
// StereoPairTiming (pairs beyond max_skew dropped, the older side grabbed again).
#pragma once

#include <string>

#include "embedded_stereo/capture/frame_decoder.h"
#include "embedded_stereo/capture/stereo_pair_timing.h"
#include "embedded_stereo/capture/stereo_source.h"
#include "embedded_stereo/capture/stereo_source_options.h"
#include "embedded_stereo/capture/v4l2_device.h"

namespace embedded_stereo {

// The settings of one device from the source options (size, rate, format, buffers).
V4l2DeviceSettings deviceSettingsOf(const StereoSourceOptions& options, const std::string& path, int width);

class V4l2StereoSource : public StereoSource {
 public:
  // Uses left_device, right_device, width, height, rate, pixel_format, bayer_pattern,
  // max_skew and buffers of `options` (validated by makeStereoSource()).
  explicit V4l2StereoSource(const StereoSourceOptions& options);

  // Opens both devices (each error names its device).
  Status open() override;
  // Dequeues a left and a right frame, re-grabs the older side while |skew| > max_skew, then
  // decodes both. A corrupt frame is counted and the pair grabbed again within the timeout.
  Status grab(double timeout_s, StereoFrame* frame) override;
  void close() override;
  std::string describe() const override;
  StereoSourceStatistics statistics() const override { return timing_.statistics(); }

 private:
  StereoSourceOptions options_;
  V4l2Device left_, right_;
  FrameDecoder left_decoder_, right_decoder_;
  StereoPairTiming timing_;
};

}  // namespace embedded_stereo
