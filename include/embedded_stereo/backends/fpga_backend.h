// The FPGA backend ("embedded_stereo/fpga"): SAD matching offloaded to the FPGA device of
// hw/registers.yaml, with the CPU backend as the fallback that loses no frame. The device is
// a board (uio:/dev/uioN), the fpga_emulator process (shm:NAME) or the emulator's device
// in-process (model); the driver is the same for all three.
//
// Every frame gives evidence equal bit for bit to the CPU backend's: from the device, or,
// when the device fails (no interrupt within device_timeout, a refused run, results of
// another run or with a wrong checksum, the device gone) or lies (input checksums other than
// the upload's, result words or cycle counts no correct core gives, a sample of verify_pixels
// pixels recomputed on the host that differs), from the fallback, after a reset of the core. A device that is gone is probed again with back-off (0.5 s doubling to 30 s) and
// used again once it answers. With fallback "none" a failed frame is an error, never output.
#pragma once

#include <memory>

#include "embedded_stereo/backends/stereo_backend.h"
#include "embedded_stereo/core/confidence_options.h"

namespace embedded_stereo {

// Pixels of every device frame recomputed on the host (fpga/sample_verifier.h): a frame
// wrong in 1 % of its pixels passes with probability 0.99^256 = 7.6 % (a device wrong in
// three frames running, 0.04 %), for about 0.2-0.4 ms of host CPU a 640x480/64 frame.
constexpr int kDefaultVerifyPixels = 256;

class FpgaBackend : public StereoBackend {
 public:
  FpgaBackend();
  ~FpgaBackend() override;

  // What the device computes: windows 3..11, up to 128 disparities in -128..255, prefilter
  // none or xsobel, 8-bit grey; subpixel and texture are computed on the host.
  BackendCapabilities capabilities() const override;
  // device, fallback, device_timeout, verify_pixels.
  std::vector<std::string> settingNames() const override;
  Status compute(const cv::Mat& left_grey, const cv::Mat& right_grey,
                 MatchingEvidence* evidence) override;
  // The compact mode (CAPABILITIES.COMPACT): one result word a pixel, the checks done on the
  // device. compactFits(): the confidence options need nothing more than the device runs (the
  // left-right check, the uniqueness check and the cost thresholds; no other check, no
  // minimum confidence, no speckle filter, fill invalidate) and their parameters fit its
  // registers. computeCompact(): the disparity after those checks, CV_32FC1 pixels (NaN
  // invalid), bit for bit compute() + ConfidenceFilter with `checks`; from the device, or on
  // a fault (or a device without the compact mode) from the fallback and the filter.
  // `producer`: "fpga (compact)" or "cpu (fallback: why)". No per-check counts.
  static bool compactFits(const ConfidenceOptions& checks);
  Status computeCompact(const cv::Mat& left_grey, const cv::Mat& right_grey, const ConfidenceOptions& checks,
                        cv::Mat* disparity, std::string* producer);
  // OK on the device, WARN on the fallback, ERROR with neither; fault counts, frames on
  // each, the frame rate the hardware would reach (timing model).
  BackendStatus status() const override;

 protected:
  // Settings: device (model), fallback (embedded_stereo/cpu or none), device_timeout
  // (seconds per band, > 0; 1.0), verify_pixels (pixels a frame recomputed on the host,
  // 0 none; kDefaultVerifyPixels).
  Status onInitialize(const BackendSettings& settings) override;
  Status onConfigure(const MatcherOptions& options, const EvidenceRequest& request) override;

 private:
  struct State;
  std::unique_ptr<State> state_;
};

}  // namespace embedded_stereo
