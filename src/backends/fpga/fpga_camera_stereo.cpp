#include "fpga_camera_stereo.h"

#include <algorithm>

#include "embedded_stereo/core/disparity.h"

namespace embedded_stereo {
namespace fpga {

Status FpgaCameraStereo::open(const CameraStereoSettings& settings, const MatcherOptions& options,
                              const ConfidenceOptions& checks) {
  close();
  if (!FpgaBackend::compactFits(checks)) {
    return Status::Error("cameras matched on the device: these confidence options need the host's confidence filter "
                         "(the device runs the left-right, uniqueness and cost threshold checks only)");
  }
  if (settings.verify_pixels < 0 || settings.verify_rows < 1) {
    return Status::Error("verify_pixels must be >= 0 and verify_rows >= 1");
  }
  settings_ = settings;
  options_ = options;
  compact_ = compactChecksOf(checks);
  Status s = filter_.setOptions(checks);
  if (s.ok()) s = fallback_.configure(options, filter_.evidenceRequest());
  if (s.ok()) s = camera_.open(settings.device, settings.device_timeout);
  if (s.ok()) s = driver_.open(camera_.link(), settings.device_timeout);
  if (s.ok() && !driver_.hasCompactMode()) s = Status::Error(settings.device + " has no compact mode");
  if (s.ok()) s = camera_.configure(settings.width, settings.height);
  if (s.ok() && planBandsInPlace(settings.width, settings.height, options.window_size,
                                 options.prefilter == Prefilter::kSobelX, result::kCompactWords,
                                 camera_.layout().base, driver_.hasOverlap())
                    .empty()) {
    s = Status::Error("no band of " + std::to_string(settings.width) + "x" + std::to_string(settings.height) +
                      " fits beside the frame buffers");
  }
  if (s.ok()) s = camera_.start();
  if (!s.ok()) close();
  return s;
}

void FpgaCameraStereo::close() {
  driver_.close();
  camera_.close();
}

int FpgaCameraStereo::verify(bool images_read, CameraStereoFrame* f, std::string* reason) {
  if (settings_.verify_pixels == 0) return 0;
  const uint32_t seed = pairs_seen_;
  if (images_read) {
    return verifier_.verifyCompact(f->left, f->right, options_, compact_, words_, seed, settings_.verify_pixels,
                                   reason);
  }
  // A block of output rows, placed by the pair's number (over the frame's matched rows), read
  // out with the rows their windows and the prefilter reach.
  const int H = settings_.height, r = options_.window_size / 2;
  const int context = r + (options_.prefilter == Prefilter::kSobelX ? 1 : 0);
  const int block = std::min(settings_.verify_rows, H - 2 * r);
  const int span = H - 2 * r - block + 1;
  const int first = r + static_cast<int>((seed * 2654435761u >> 8) % static_cast<uint32_t>(span));
  const Status s = camera_.copyHeldRows(first - context, block + 2 * context, &sample_left_, &sample_right_,
                                        &f->report.bus_words);
  if (!s.ok()) {
    *reason = s.message();
    return settings_.verify_pixels;
  }
  return verifier_.verifyCompact(sample_left_, sample_right_, options_, compact_, words_, seed,
                                 settings_.verify_pixels, reason, cv::Range(first, first + block));
}

Status FpgaCameraStereo::next(double timeout_s, bool with_images, CameraStereoFrame* f) {
  FramePair frames;
  Status s = camera_.holdPair(timeout_s, &f->pair, &frames);
  if (!s.ok()) return s;
  ++pairs_seen_;
  f->report = FrameReport();
  f->verify_cpu_ms = 0;
  f->images = false;
  std::string reason;
  DeviceFault fault = driver_.matchCompactInPlace(frames, options_, compact_, settings_.device_timeout, &words_,
                                                  &reason, &f->report);
  bool images_read = false;
  if (fault == DeviceFault::kNone && with_images) {
    s = camera_.copyHeld(&f->left, &f->right, &f->report.bus_words);
    if (!s.ok()) {
      reason = s.message();
      fault = DeviceFault::kInputChecksum;
    }
    images_read = f->images = s.ok();
    if (images_read) ++counters_.images_read;
  }
  if (fault == DeviceFault::kNone) {
    const double started = threadCpuMs();
    const int wrong = verify(images_read, f, &reason);
    f->verify_cpu_ms = threadCpuMs() - started;
    if (wrong > 0) {
      reason = std::to_string(wrong) + " of " + std::to_string(settings_.verify_pixels) +
               " pixels recomputed on the host differ; " + reason;
      fault = DeviceFault::kVerification;
    }
  }
  if (fault == DeviceFault::kNone) {
    ++counters_.pairs_device;
    last_device_seconds_ = f->report.modelledSeconds();
    toFloatDisparity(words_, &f->disparity);
    f->producer = "fpga (compact, in place)";
    return camera_.releaseHeld();
  }
  // The fallback: the pair read out of its frame buffer (as the cameras wrote it, by the line
  // checksums) and matched on the CPU with the same checks.
  ++counters_.faults[static_cast<int>(fault)];
  const std::string why = std::string(toString(fault)) + ": " + reason;
  if (fault != DeviceFault::kGone) driver_.reset(settings_.device_timeout);
  s = camera_.copyHeld(&f->left, &f->right);
  const Status released = camera_.releaseHeld();
  if (!s.ok()) {
    ++counters_.pairs_lost;
    return Status::Error("pair " + std::to_string(f->pair.sequence) + " lost (" + why + "): " + s.message());
  }
  if (!released.ok()) return released;
  f->images = true;
  ++counters_.images_read;
  ConfidenceStatistics statistics;
  s = fallback_.compute(f->left, f->right, &fallback_evidence_);
  if (s.ok()) s = filter_.apply(fallback_evidence_, &f->disparity, &confidence_, &statistics);
  if (!s.ok()) return s;
  ++counters_.pairs_fallback;
  f->producer = "cpu (fallback: " + why + ")";
  return Status::Ok();
}

}  // namespace fpga
}  // namespace embedded_stereo
