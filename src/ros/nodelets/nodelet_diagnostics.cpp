#include "nodelet_diagnostics.h"

#include <algorithm>

namespace embedded_stereo {

void NodeletDiagnostics::init(ros::NodeHandle& nh, ros::NodeHandle& private_nh,
                              const std::string& name) {
  private_nh.param("diagnostic_min_rate", min_rate_, 1.0);
  private_nh.param("diagnostic_max_rate", max_rate_, 1000.0);
  updater_.reset(new diagnostic_updater::Updater(nh, private_nh, name));
  updater_->setHardwareID("none");
  rate_.reset(new diagnostic_updater::FrequencyStatus(
      diagnostic_updater::FrequencyStatusParam(&min_rate_, &max_rate_, 0.1, 10), "output rate"));
  updater_->add(*rate_);
  updater_->add("processing", this, &NodeletDiagnostics::report);
  timer_ = nh.createTimer(ros::Duration(1.0), [this](const ros::TimerEvent&) { updater_->update(); });
}

void NodeletDiagnostics::outputPublished() {
  if (rate_) rate_->tick();
}

void NodeletDiagnostics::computeTime(double ms) {
  std::lock_guard<std::mutex> lock(mutex_);
  last_ms_ = ms;
  total_ms_ += ms;
  max_ms_ = std::max(max_ms_, ms);
  ++frames_;
}

void NodeletDiagnostics::rejected(const std::string& reason) {
  std::lock_guard<std::mutex> lock(mutex_);
  ++rejected_;
  last_rejection_ = reason;
}

void NodeletDiagnostics::report(diagnostic_updater::DiagnosticStatusWrapper& status) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (rejected_ > rejected_reported_) {
    status.summaryf(diagnostic_msgs::DiagnosticStatus::WARN, "%ld input frame(s) rejected: %s",
                    rejected_ - rejected_reported_, last_rejection_.c_str());
  } else {
    status.summary(diagnostic_msgs::DiagnosticStatus::OK, "inputs ok");
  }
  rejected_reported_ = rejected_;
  status.add("frames processed", frames_);
  status.add("last compute time (ms)", last_ms_);
  status.add("mean compute time (ms)", frames_ > 0 ? total_ms_ / frames_ : 0.0);
  status.add("max compute time (ms)", max_ms_);
  status.add("rejected inputs", rejected_);
  status.add("last rejection", last_rejection_);
}

}  // namespace embedded_stereo
