#include "embedded_stereo/backends/fpga_backend.h"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <mutex>

#include "embedded_stereo/backends/cpu_backend.h"
#include "embedded_stereo/core/confidence_filter.h"
#include "embedded_stereo/core/sad_matcher.h"
#include "fpga/device_link.h"
#include "fpga/fpga_driver.h"
#include "fpga/sample_verifier.h"

namespace embedded_stereo {

using Clock = std::chrono::steady_clock;

struct FpgaBackend::State {
  // Settings.
  std::string device = "model";
  std::string fallback_name = "embedded_stereo/cpu";
  double device_timeout = 1.0;
  int verify_pixels = kDefaultVerifyPixels;

  fpga::FpgaDriver driver;
  fpga::SampleVerifier verifier;
  std::unique_ptr<CpuBackend> fallback;  // null with fallback "none"

  // Device state (guarded by mutex: status() may be called from another thread).
  mutable std::mutex mutex;
  bool on_device = false;  // false: gone, probed again at next_probe
  Clock::time_point next_probe;
  double backoff_s = 0.5;
  long frames_device = 0, frames_fallback = 0, frames_dropped = 0, probes = 0;
  long faults[fpga::kDeviceFaultKinds] = {};  // by fpga::DeviceFault
  long frames_verified = 0;
  double verify_cpu_ms = 0;  // the last frame's sample
  std::string last_fault;
  fpga::FrameReport last_report;

  // The compact mode's words of the last frame, and the fallback's evidence and filter.
  cv::Mat compact_words;
  MatchingEvidence fallback_evidence;
  ConfidenceFilter fallback_filter;

  // A frame the device did not give (`why`): counted for the fallback, or with fallback none
  // dropped with an error.
  Status fallbackFor(const std::string& why) {
    if (!fallback) {
      ++frames_dropped;
      return Status::Error("fpga: " + why + "; frame dropped (fallback none)");
    }
    ++frames_fallback;
    return Status::Ok();
  }

  bool runOnDevice(const cv::Mat& left, const MatcherOptions& o,
                   const std::function<fpga::DeviceFault(std::string*)>& run,
                   const std::function<int(std::string*)>& verify, std::string* why);

  // After the device failed or could not be opened: probe it again after the back-off.
  void lost(const std::string& why) {
    on_device = false;
    last_fault = why;
    next_probe = Clock::now() + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(backoff_s));
    backoff_s = std::min(backoff_s * 2.0, 30.0);
  }
  void probe() {
    ++probes;
    const Status s = driver.open(device, device_timeout);
    if (s.ok()) {
      on_device = true;
      backoff_s = 0.5;
    } else {
      lost(s.message());
    }
  }
};

FpgaBackend::FpgaBackend() : state_(new State) { state_->fallback.reset(new CpuBackend); }
FpgaBackend::~FpgaBackend() = default;

BackendCapabilities FpgaBackend::capabilities() const {
  BackendCapabilities c;
  c.name = "fpga";
  c.min_window_size = fpga::limits::kMinWindow;
  c.max_window_size = fpga::limits::kMaxWindow;
  c.min_min_disparity = fpga::limits::kMinMinDisparity;
  c.max_disparity = fpga::limits::kMaxMaxDisparity;
  c.max_disparity_range = fpga::limits::kMaxRange;
  c.max_width = fpga::limits::kMaxWidth;
  c.mono16 = false;
  c.small_window = false;
  c.texture = true;  // on the host, from the unfiltered image
  c.prefilters.clear();
  if (fpga::limits::kPrefilterNone) c.prefilters.push_back(Prefilter::kNone);
  if (fpga::limits::kPrefilterXSobel) c.prefilters.push_back(Prefilter::kSobelX);
  // costs and aggregations: the defaults, SAD over the window.
  c.matching_limit = "the FPGA core computes SAD over the window only; census costs and "
                     "semi-global aggregation run on the cpu backend";
  return c;
}

std::vector<std::string> FpgaBackend::settingNames() const {
  return {"device", "fallback", "device_timeout", "verify_pixels"};
}

Status FpgaBackend::onInitialize(const BackendSettings& settings) {
  State& s = *state_;
  for (const auto& kv : settings) {
    if (kv.first == "device") {
      const Status name = fpga::checkDeviceName(kv.second);
      if (!name.ok()) return name;
      s.device = kv.second;
    } else if (kv.first == "fallback") {
      if (kv.second != "embedded_stereo/cpu" && kv.second != "none") {
        return Status::Error("fallback '" + kv.second + "': use embedded_stereo/cpu or none");
      }
      s.fallback_name = kv.second;
    } else if (kv.first == "device_timeout") {
      char* end = nullptr;
      const double t = std::strtod(kv.second.c_str(), &end);
      if (end == kv.second.c_str() || *end != '\0' || !(t > 0.0) || t > 60.0) {
        return Status::Error("device_timeout '" + kv.second + "': seconds, > 0 and <= 60");
      }
      s.device_timeout = t;
    } else if (kv.first == "verify_pixels") {
      char* end = nullptr;
      const long n = std::strtol(kv.second.c_str(), &end, 10);
      if (end == kv.second.c_str() || *end != '\0' || n < 0 || n > 100000) {
        return Status::Error("verify_pixels '" + kv.second + "': pixels a frame, 0 (none) to 100000");
      }
      s.verify_pixels = static_cast<int>(n);
    }
  }
  if (s.fallback_name == "none") s.fallback.reset();
  std::lock_guard<std::mutex> lock(s.mutex);
  s.probe();
  return Status::Ok();  // a device that is not there yet is used once it answers
}

Status FpgaBackend::onConfigure(const MatcherOptions& options, const EvidenceRequest& request) {
  if (state_->fallback) return state_->fallback->configure(options, request);
  return Status::Ok();
}

// A frame on the device: the probe of a lost device, the run, the sample, and on a fault its
// count, the reset (or the loss of the device) and the reason; false when the frame must come
// from the fallback (`why` says why). Called with the mutex held.
bool FpgaBackend::State::runOnDevice(const cv::Mat& left, const MatcherOptions& o,
                                     const std::function<fpga::DeviceFault(std::string*)>& run,
                                     const std::function<int(std::string*)>& verify, std::string* why) {
  if (left.depth() != CV_8U) {
    *why = "the device matches 8-bit images only";
    return false;
  }
  if (left.cols > fpga::limits::kMaxWidth) {
    *why = "the device's rows hold " + std::to_string(fpga::limits::kMaxWidth) + " pixels, the image " +
           std::to_string(left.cols);
    return false;
  }
  if (fpga::planBands(left.cols, left.rows, o).size() > static_cast<size_t>(fpga::kMaxBands)) {
    *why = "the image needs more than " + std::to_string(fpga::kMaxBands) + " bands";
    return false;
  }
  if (!on_device && Clock::now() >= next_probe) probe();
  if (!on_device) {
    *why = "device unavailable: " + last_fault;
    return false;
  }
  std::string reason;
  fpga::DeviceFault fault = run(&reason);
  if (fault == fpga::DeviceFault::kNone && verify_pixels > 0) {
    // The device is not trusted: a sample of its pixels recomputed here (sample_verifier.h).
    const double started = fpga::threadCpuMs();
    const int wrong = verify(&reason);
    verify_cpu_ms = fpga::threadCpuMs() - started;
    ++frames_verified;
    if (wrong > 0) {
      reason = std::to_string(wrong) + " of " + std::to_string(verify_pixels) +
               " pixels recomputed on the host differ; " + reason;
      fault = fpga::DeviceFault::kVerification;
    }
  }
  if (fault == fpga::DeviceFault::kNone) {
    ++frames_device;
    return true;
  }
  ++faults[static_cast<int>(fault)];
  *why = std::string(fpga::toString(fault)) + ": " + reason;
  if (fault == fpga::DeviceFault::kGone || !driver.reset(device_timeout)) {
    driver.close();
    lost(*why);
  } else {
    last_fault = *why;
  }
  return false;
}

Status FpgaBackend::compute(const cv::Mat& left, const cv::Mat& right, MatchingEvidence* evidence) {
  State& s = *state_;
  const MatcherOptions& o = options();
  Status status = checkMatchingInput(left, right, o.window_size);
  if (!status.ok()) return status;
  std::unique_lock<std::mutex> lock(s.mutex);
  std::string why;
  fpga::FrameReport report;
  const bool device = s.runOnDevice(
      left, o, [&](std::string* reason) { return s.driver.match(left, right, o, s.device_timeout, evidence, reason, &report); },
      [&](std::string* reason) {
        return s.verifier.verify(left, right, o, *evidence, static_cast<uint32_t>(s.frames_verified), s.verify_pixels,
                                 reason);
      },
      &why);
  if (device) {
    s.last_report = report;
    lock.unlock();
    evidence->setProducer(o, "fpga");
    evidence->small_window_disparity.release();
    if (request().texture) {
      computeWindowVariance(left, o.window_size, &evidence->texture);
    } else {
      evidence->texture.release();
    }
    return Status::Ok();
  }
  status = s.fallbackFor(why);
  if (!status.ok()) return status;
  lock.unlock();
  status = s.fallback->compute(left, right, evidence);
  if (status.ok()) evidence->backend = "cpu (fallback: " + why + ")";
  return status;
}

bool FpgaBackend::compactFits(const ConfidenceOptions& c) {
  return !c.multi_window_check && !c.second_best_check && !c.texture_check && !c.speckle_check &&
         c.min_confidence <= 0.0 && c.fill == FillStrategy::kInvalidate && fpga::compactChecksFit(fpga::compactChecksOf(c));
}

Status FpgaBackend::computeCompact(const cv::Mat& left, const cv::Mat& right, const ConfidenceOptions& c,
                                   cv::Mat* disparity, std::string* producer) {
  State& s = *state_;
  const MatcherOptions& o = options();
  if (!compactFits(c)) return Status::Error("fpga: these confidence options need the host's confidence filter");
  Status status = checkMatchingInput(left, right, o.window_size);
  if (!status.ok()) return status;
  const fpga::CompactChecks checks = fpga::compactChecksOf(c);
  std::unique_lock<std::mutex> lock(s.mutex);
  std::string why;
  fpga::FrameReport report;
  // A device without the compact mode: matchCompact() refuses the frame (a device error).
  const bool device = s.runOnDevice(
      left, o,
      [&](std::string* reason) {
        return s.driver.matchCompact(left, right, o, checks, s.device_timeout, &s.compact_words, reason, &report);
      },
      [&](std::string* reason) {
        return s.verifier.verifyCompact(left, right, o, checks, s.compact_words,
                                        static_cast<uint32_t>(s.frames_verified), s.verify_pixels, reason);
      },
      &why);
  if (device) {
    s.last_report = report;
    toFloatDisparity(s.compact_words, disparity);
    lock.unlock();
    *producer = "fpga (compact)";
    return Status::Ok();
  }
  status = s.fallbackFor(why);
  if (!status.ok()) return status;
  lock.unlock();
  // The same checks on the CPU: its evidence through the confidence filter with them alone.
  status = s.fallback->compute(left, right, &s.fallback_evidence);
  if (status.ok()) status = s.fallback_filter.setOptions(c);
  cv::Mat confidence;
  ConfidenceStatistics statistics;
  if (status.ok()) status = s.fallback_filter.apply(s.fallback_evidence, disparity, &confidence, &statistics);
  if (status.ok()) *producer = "cpu (fallback: " + why + ")";
  return status;
}

BackendStatus FpgaBackend::status() const {
  const State& s = *state_;
  std::lock_guard<std::mutex> lock(s.mutex);
  BackendStatus b;
  if (s.on_device) {
    b.summary = "on the device " + s.driver.deviceName();
  } else if (s.fallback) {
    b.level = BackendStatus::kWarn;
    b.summary = "on the fallback (cpu): " + s.last_fault;
  } else {
    b.level = BackendStatus::kError;
    b.summary = "no backend: the device failed and fallback is none: " + s.last_fault;
  }
  auto add = [&b](const std::string& key, const std::string& value) { b.values.emplace_back(key, value); };
  add("device", s.device);
  add("fallback", s.fallback_name);
  add("frames on the device", std::to_string(s.frames_device));
  add("frames on the fallback", std::to_string(s.frames_fallback));
  add("frames dropped", std::to_string(s.frames_dropped));
  static const char* const names[fpga::kDeviceFaultKinds] = {
      "", "faults: timeout", "faults: device error", "faults: frame id", "faults: checksum",
      "faults: device gone", "faults: input checksum", "faults: implausible results", "faults: verification"};
  for (int i = 1; i < fpga::kDeviceFaultKinds; ++i) add(names[i], std::to_string(s.faults[i]));
  add("verified pixels a frame", std::to_string(s.verify_pixels));
  add("probes", std::to_string(s.probes));
  add("last fault", s.last_fault);
  const double seconds = s.last_report.modelledSeconds();
  char text[64];
  std::snprintf(text, sizeof(text), "%.2f", seconds > 0 ? 1.0 / seconds : 0.0);
  add("modelled hardware frame rate (Hz)", text);
  std::snprintf(text, sizeof(text), "%.2f", s.last_report.cycles / fpga::timing::kLogicClockHz * 1e3);
  add("modelled device time (ms)", text);
  std::snprintf(text, sizeof(text), "%.2f", s.last_report.bus_words * fpga::timing::kCpuBusWordSeconds * 1e3);
  add("modelled CPU bus time (ms)", text);
  std::snprintf(text, sizeof(text), "%.3f", s.last_report.drive_cpu_ms);
  add("host CPU driving the device (ms)", text);
  std::snprintf(text, sizeof(text), "%.3f", s.last_report.read_back_cpu_ms);
  add("host CPU reading the results back (ms)", text);
  std::snprintf(text, sizeof(text), "%.3f", s.last_report.convert_ms);
  add("of it converting them to evidence (ms)", text);
  std::snprintf(text, sizeof(text), "%.3f", s.verify_cpu_ms);
  add("host CPU verifying the sample (ms)", text);
  return b;
}

}  // namespace embedded_stereo
