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

void NodeletDiagnostics::setSyncSource(std::function<SyncStatistics()> source) {
  std::lock_guard<std::mutex> lock(mutex_);
  sync_source_ = std::move(source);
}

void NodeletDiagnostics::setBackendSource(std::function<BackendStatus()> source) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    backend_source_ = std::move(source);
  }
  if (updater_) updater_->add("backend", this, &NodeletDiagnostics::reportBackend);
}

void NodeletDiagnostics::reportBackend(diagnostic_updater::DiagnosticStatusWrapper& status) {
  std::function<BackendStatus()> source;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    source = backend_source_;
  }
  const BackendStatus b = source ? source() : BackendStatus();
  const unsigned char level = b.level == BackendStatus::kError ? diagnostic_msgs::DiagnosticStatus::ERROR
                              : b.level == BackendStatus::kWarn ? diagnostic_msgs::DiagnosticStatus::WARN
                                                                : diagnostic_msgs::DiagnosticStatus::OK;
  status.summary(level, b.summary);
  for (const auto& kv : b.values) status.add(kv.first, kv.second);
}

void NodeletDiagnostics::report(diagnostic_updater::DiagnosticStatusWrapper& status) {
  std::lock_guard<std::mutex> lock(mutex_);
  // Every problem since the last report makes the status WARN, each named in the summary.
  std::string problems;
  auto problem = [&problems](const std::string& text) {
    problems += (problems.empty() ? "" : "; ") + text;
  };
  if (rejected_ > rejected_reported_) {
    problem(std::to_string(rejected_ - rejected_reported_) + " input frame(s) rejected: " +
            last_rejection_);
  }
  rejected_reported_ = rejected_;
  SyncStatistics sync;
  if (sync_source_) {
    sync = sync_source_();
    long unpaired = 0;
    for (long n : sync.unpaired) unpaired += n;
    if (unpaired > unpaired_reported_) {
      problem(std::to_string(unpaired - unpaired_reported_) + " input message(s) unpaired");
    }
    if (sync.resets > resets_reported_) problem("synchronisation reset: " + sync.last_reset);
    unpaired_reported_ = unpaired;
    resets_reported_ = sync.resets;
  }
  if (problems.empty()) {
    status.summary(diagnostic_msgs::DiagnosticStatus::OK, "inputs ok");
  } else {
    status.summary(diagnostic_msgs::DiagnosticStatus::WARN, problems);
  }
  status.add("frames processed", frames_);
  status.add("last compute time (ms)", last_ms_);
  status.add("mean compute time (ms)", frames_ > 0 ? total_ms_ / frames_ : 0.0);
  status.add("max compute time (ms)", max_ms_);
  status.add("rejected inputs", rejected_);
  status.add("last rejection", last_rejection_);
  if (sync_source_) {
    status.add("synchronised sets", sync.sets);
    for (size_t i = 0; i < sync.inputs.size(); ++i) {
      status.add("received " + sync.inputs[i], sync.received[i]);
      status.add("unpaired " + sync.inputs[i], sync.unpaired[i]);
    }
    status.add("synchronisation resets", sync.resets);
    status.add("last synchronisation reset", sync.last_reset);
  }
}

}  // namespace embedded_stereo
