// Depth from the FPGA's own cameras, matched where they lie (thesis 2.6: the M6 wires both
// cameras to the FPGA): each pair the camera interfaces wrote into a frame buffer is held there
// and matched by the core in the compact mode, with nothing uploaded over the CPU bus; one
// result word a pixel comes back. The camera driver and the matching driver share one link.
//
// The device is not trusted, as on the upload path: each band's input checksums must be what
// the camera interfaces' line checksums give (a frame buffer scribbled on between the camera
// and the core is caught), its words plausible, and a sample of pixels is recomputed on the
// host from a block of rows read out of the frame buffer (checked against the line
// checksums). A device fault costs no pair: the pair is read out of its frame buffer and
// matched by the CPU backend and the confidence filter with the same checks, bit for bit what
// the device gives. The images themselves cross the bus only when asked for (someone
// subscribes to them).
#pragma once

#include <string>

#include <opencv2/core.hpp>

#include "embedded_stereo/backends/cpu_backend.h"
#include "embedded_stereo/backends/fpga_backend.h"
#include "embedded_stereo/core/confidence_filter.h"
#include "embedded_stereo/core/confidence_options.h"
#include "embedded_stereo/core/matcher_options.h"
#include "fpga_camera.h"
#include "fpga_driver.h"
#include "sample_verifier.h"

namespace embedded_stereo {
namespace fpga {

struct CameraStereoSettings {
  std::string device = "model";   // as FpgaDriver::open() takes it; the device needs cameras and the compact mode
  int width = 0, height = 0;      // the cameras' frame size
  double device_timeout = 1.0;    // seconds a band, and a camera command
  int verify_pixels = kDefaultVerifyPixels;  // pixels a pair recomputed on the host (0: none)
  int verify_rows = 4;            // output rows a pair's sample is drawn from (read out with their windows)
};

// One pair's outcome.
struct CameraStereoFrame {
  CameraPair pair;
  cv::Mat disparity;    // CV_32FC1 in pixels, NaN invalid: the disparity after the checks
  cv::Mat left, right;  // CV_8UC1, the pair's images when `images` (else an earlier pair's, or empty)
  bool images = false;  // left and right hold this pair's images (asked for, or read out for the fallback)
  std::string producer;  // "fpga (compact, in place)" or "cpu (fallback: why)"
  FrameReport report;    // the device's part: cycles, and every bus word (the sample's rows and the images included)
  double verify_cpu_ms = 0;  // of the host's time, the sample
};

struct CameraStereoCounters {
  long pairs_device = 0, pairs_fallback = 0;
  long pairs_lost = 0;  // the device failed and the frame buffer no longer held what the cameras wrote
  long images_read = 0;  // pairs whose images were read out (asked for, or for the fallback)
  long faults[kDeviceFaultKinds] = {};  // by DeviceFault
};

class FpgaCameraStereo {
 public:
  // Opens the device, checks that it has both cameras and the compact mode and that `checks`
  // fit it (FpgaBackend::compactFits()), configures the frame buffers and the fallback, and
  // starts the cameras.
  Status open(const CameraStereoSettings& settings, const MatcherOptions& options, const ConfidenceOptions& checks);
  void close();

  // Waits up to `timeout_s` for the next pair, matches it where it lies and releases it.
  // `with_images`: the pair's images read out too. An error when no pair came (the cameras'
  // reason), or when the device failed and its frame buffer no longer holds what the cameras
  // wrote, so that no one can match the pair (the pair is lost: said, never output wrong).
  Status next(double timeout_s, bool with_images, CameraStereoFrame* frame);

  const CameraStereoCounters& counters() const { return counters_; }
  // The frame rate the M6 would reach for the last pair from the device (its cycles and bus
  // words, docs/fpga_interface.md), 0 before one.
  double modelledFrameRate() const { return last_device_seconds_ > 0 ? 1.0 / last_device_seconds_ : 0.0; }
  const FpgaCamera& camera() const { return camera_; }

 private:
  // The pair's sample: a block of verify_rows output rows read out with their windows, or the
  // whole images when they were read out anyway.
  int verify(bool images_read, CameraStereoFrame* frame, std::string* reason);

  CameraStereoSettings settings_;
  MatcherOptions options_;
  CompactChecks compact_;
  FpgaCamera camera_;
  FpgaDriver driver_;
  SampleVerifier verifier_;
  CpuBackend fallback_;
  ConfidenceFilter filter_;
  MatchingEvidence fallback_evidence_;
  cv::Mat words_, confidence_, sample_left_, sample_right_;
  CameraStereoCounters counters_;
  uint32_t pairs_seen_ = 0;
  double last_device_seconds_ = 0;
};

}  // namespace fpga
}  // namespace embedded_stereo
