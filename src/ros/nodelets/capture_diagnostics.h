// The capture nodelet's diagnostics status: the source, its state (idle, streaming, finished,
// error with the reason), the measured pair rate, the left/right skew (last, largest |skew|),
// dropped pairs and decode errors. Written by the capture thread, read by the diagnostics
// timer; every member function is thread-safe.
#pragma once

#include <mutex>
#include <string>

#include <diagnostic_updater/diagnostic_updater.h>
#include <ros/ros.h>

#include "embedded_stereo/capture/stereo_source.h"

namespace embedded_stereo {

class CaptureDiagnostics {
 public:
  enum class State { kIdle, kOpening, kStreaming, kFinished, kError };

  void init(ros::NodeHandle& nh, ros::NodeHandle& private_nh, const std::string& name,
            const std::string& source, double expected_rate) {
    std::lock_guard<std::mutex> lock(mutex_);
    source_ = source;
    expected_rate_ = expected_rate;
    updater_.reset(new diagnostic_updater::Updater(nh, private_nh, name));
    updater_->setHardwareID(source);
    updater_->add("capture", this, &CaptureDiagnostics::report);
    last_report_ = ros::WallTime::now();
    timer_ = nh.createWallTimer(ros::WallDuration(1.0), [this](const ros::WallTimerEvent&) { updater_->update(); });
  }
  void setState(State state, const std::string& reason = "") {
    std::lock_guard<std::mutex> lock(mutex_);
    state_ = state;
    if (state == State::kError) last_error_ = reason;
  }
  // One attempt to open the source (the first and every retry).
  void openAttempt() {
    std::lock_guard<std::mutex> lock(mutex_);
    ++open_attempts_;
  }
  void published(const StereoSourceStatistics& statistics) {
    std::lock_guard<std::mutex> lock(mutex_);
    ++published_;
    statistics_ = statistics;
  }
  void calibrationMismatch(const std::string& problem) {
    std::lock_guard<std::mutex> lock(mutex_);
    calibration_problem_ = problem;
  }

 private:
  void report(diagnostic_updater::DiagnosticStatusWrapper& status) {
    std::lock_guard<std::mutex> lock(mutex_);
    const ros::WallTime now = ros::WallTime::now();
    const double seconds = (now - last_report_).toSec();
    const double rate = seconds > 0 ? double(published_ - published_reported_) / seconds : 0.0;
    const uint64_t dropped_new = statistics_.dropped_skew - dropped_reported_;
    last_report_ = now;
    published_reported_ = published_;
    dropped_reported_ = statistics_.dropped_skew;
    using diagnostic_msgs::DiagnosticStatus;
    switch (state_) {
      case State::kIdle: status.summary(DiagnosticStatus::OK, "idle: no subscribers"); break;
      case State::kOpening: status.summary(DiagnosticStatus::OK, "opening " + source_); break;
      case State::kFinished: status.summary(DiagnosticStatus::OK, "finished: the files have been played"); break;
      case State::kError: status.summary(DiagnosticStatus::ERROR, last_error_); break;
      case State::kStreaming:
        if (!calibration_problem_.empty()) {
          status.summary(DiagnosticStatus::WARN, calibration_problem_);
        } else if (dropped_new > 0) {
          status.summary(DiagnosticStatus::WARN, "streaming; " + std::to_string(dropped_new) +
                                                     " pair(s) dropped for skew beyond max_skew");
        } else {
          status.summary(DiagnosticStatus::OK, "streaming");
        }
        break;
    }
    status.add("source", source_);
    status.add("state", stateName());
    status.add("last error", last_error_);
    status.add("rate (Hz)", rate);
    status.add("requested rate (Hz)", expected_rate_);
    status.add("open attempts", open_attempts_);
    status.add("pairs published", published_);
    status.add("last skew (ms)", statistics_.last_skew_ms);
    status.add("max |skew| (ms)", statistics_.max_abs_skew_ms);
    status.add("dropped pairs (skew)", statistics_.dropped_skew);
    status.add("decode errors", statistics_.decode_errors);
    status.add("camera_info problem", calibration_problem_);
  }
  const char* stateName() const {
    switch (state_) {
      case State::kIdle: return "idle";
      case State::kOpening: return "opening";
      case State::kStreaming: return "streaming";
      case State::kFinished: return "finished";
      case State::kError: return "error";
    }
    return "";
  }

  std::mutex mutex_;
  std::unique_ptr<diagnostic_updater::Updater> updater_;
  ros::WallTimer timer_;
  std::string source_, last_error_, calibration_problem_;
  double expected_rate_ = 0;
  State state_ = State::kIdle;
  StereoSourceStatistics statistics_;
  uint64_t open_attempts_ = 0, published_ = 0, published_reported_ = 0, dropped_reported_ = 0;
  ros::WallTime last_report_;
};

}  // namespace embedded_stereo
