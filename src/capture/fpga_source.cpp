// The FPGA capture source: FpgaCamera (the camera interfaces' driver) behind StereoSource.
#include "embedded_stereo/capture/fpga_source.h"

#include <chrono>
#include <cmath>

#include "../backends/fpga/fpga_camera.h"
#include "embedded_stereo/capture/stereo_pair_timing.h"

namespace embedded_stereo {
namespace {

// Seconds each camera command may take to be acknowledged.
constexpr double kCommandTimeoutS = 1.0;

class FpgaStereoSource : public StereoSource {
 public:
  explicit FpgaStereoSource(const StereoSourceOptions& options)
      : options_(options), timing_(static_cast<int64_t>(std::llround(options.max_skew * 1e9))) {}

  Status open() override {
    close();
    Status s = camera_.open(options_.fpga_device, kCommandTimeoutS);
    if (s.ok()) s = camera_.configure(options_.width, options_.height);
    if (s.ok()) s = camera_.start();
    if (!s.ok()) {
      camera_.close();
      return Status::Error(describe() + ": " + s.message());
    }
    timing_.reset();
    next_due_ns_ = 0;
    return Status::Ok();
  }

  Status grab(double timeout_s, StereoFrame* frame) override {
    if (!camera_.isOpen()) return Status::Error(describe() + ": not open");
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
    const int64_t period_ns = options_.rate > 0 ? static_cast<int64_t>(1e9 / options_.rate) : 0;
    // Pairs passed over (skew, pacing) end the wait too once their stamps span the timeout:
    // the device's clock bounds it as well as the host's (the model's clock runs virtually).
    int64_t first_ns = 0;
    bool passed_over = false;
    while (true) {
      if (passed_over && last_ns_ - first_ns > static_cast<int64_t>(timeout_s * 1e9)) {
        return Status::Error(describe() + ": no pair within " + std::to_string(timeout_s) + " s: " +
                             std::to_string(timing_.statistics().dropped_skew) +
                             " pairs dropped so far for a skew beyond max_skew " + std::to_string(options_.max_skew) +
                             " s (last " + std::to_string(last_skew_ns_ * 1e-6) + " ms)");
      }
      const double left_s = std::chrono::duration<double>(deadline - std::chrono::steady_clock::now()).count();
      fpga::CameraPair pair;
      Status s = camera_.readPair(std::max(left_s, 0.0), &left_, &right_, &pair);
      if (!s.ok()) {
        const StereoSourceStatistics& stats = timing_.statistics();
        if (stats.dropped_skew > 0 && stats.delivered == 0) {
          return Status::Error(describe() + ": " + s.message() + "; " + std::to_string(stats.dropped_skew) +
                               " pairs dropped for a skew beyond max_skew " + std::to_string(options_.max_skew) + " s");
        }
        return Status::Error(describe() + ": " + s.message());
      }
      if (!passed_over) first_ns = pair.left_stamp_ns;
      last_ns_ = pair.left_stamp_ns;
      passed_over = true;  // until delivered
      // Pacing by the device's stamps: a pair is due a period after the last one kept (an
      // eighth of a period early accepted: the cameras' own period need not divide it).
      if (period_ns > 0 && next_due_ns_ != 0 && pair.left_stamp_ns < next_due_ns_ - period_ns / 8) continue;
      // The skew of the device's stamps, not of the wall-time mapping (the same clock).
      const int64_t skew_ns = pair.skewNs();
      last_skew_ns_ = skew_ns;
      if (timing_.judge(0, skew_ns) != StereoPairTiming::Decision::kDeliver) {
        timing_.countDropped();
        continue;
      }
      timing_.countDelivered(0, skew_ns);
      if (period_ns > 0) {
        next_due_ns_ = next_due_ns_ == 0 || pair.left_stamp_ns > next_due_ns_ + period_ns ? pair.left_stamp_ns + period_ns
                                                                                           : next_due_ns_ + period_ns;
      }
      frame->left = left_;
      frame->right = right_;
      frame->encoding = "mono8";
      frame->left_stamp_ns = pair.left_stamp_ns;
      frame->right_stamp_ns = pair.right_stamp_ns;
      frame->sequence = timing_.statistics().delivered - 1;
      return Status::Ok();
    }
  }

  void close() override { camera_.close(); }

  std::string describe() const override { return "fpga " + options_.fpga_device; }

  StereoSourceStatistics statistics() const override { return timing_.statistics(); }

 private:
  StereoSourceOptions options_;
  fpga::FpgaCamera camera_;
  StereoPairTiming timing_;
  cv::Mat left_, right_;   // the frames read out, reused from pair to pair
  int64_t next_due_ns_ = 0;  // rate > 0: wall time the next pair is due
  int64_t last_ns_ = 0, last_skew_ns_ = 0;  // of the last pair read out
};

}  // namespace

Status makeFpgaStereoSource(const StereoSourceOptions& options, std::unique_ptr<StereoSource>* source) {
  source->reset();
  const std::string what = "source fpga (device " + options.fpga_device + ")";
  Status s = fpga::checkDeviceName(options.fpga_device);
  if (!s.ok()) return Status::Error(what + ": " + s.message());
  if (!std::isfinite(options.max_skew) || options.max_skew <= 0) {
    return Status::Error(what + ": max_skew " + std::to_string(options.max_skew) + " must be > 0 (seconds)");
  }
  if (!std::isfinite(options.rate) || options.rate < 0) {
    return Status::Error(what + ": rate " + std::to_string(options.rate) + " must be >= 0 (Hz; 0 = every pair)");
  }
  if (options.width < fpga::camera::kMinWidth || options.width > fpga::camera::kMaxWidth ||
      options.height < fpga::camera::kMinHeight || options.height > fpga::camera::kMaxHeight) {
    return Status::Error(what + ": frames of " + std::to_string(options.width) + "x" + std::to_string(options.height) +
                         ": the FPGA's camera interfaces take " + std::to_string(fpga::camera::kMinWidth) + ".." +
                         std::to_string(fpga::camera::kMaxWidth) + " x " + std::to_string(fpga::camera::kMinHeight) +
                         ".." + std::to_string(fpga::camera::kMaxHeight));
  }
  source->reset(new FpgaStereoSource(options));
  return Status::Ok();
}

}  // namespace embedded_stereo
