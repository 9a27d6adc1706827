// Diagnostics shared by the embedded_stereo nodelets (diagnostic_updater on /diagnostics):
// output rate, compute time, rejected inputs with the last reason and, for the nodelets that
// synchronise inputs, unpaired input messages and synchronisation resets.
#pragma once

#include <functional>
#include <memory>
#include <mutex>
#include <string>

#include <diagnostic_updater/diagnostic_updater.h>
#include <diagnostic_updater/update_functions.h>
#include <ros/ros.h>

#include "embedded_stereo/backends/stereo_backend.h"
#include "sync_statistics.h"

namespace embedded_stereo {

class NodeletDiagnostics {
 public:
  // `name` is the nodelet's name. Rate bounds (Hz) come from the private parameters
  // diagnostic_min_rate (default 1) and diagnostic_max_rate (default 1000).
  void init(ros::NodeHandle& nh, ros::NodeHandle& private_nh, const std::string& name);

  // One output frame published.
  void outputPublished();
  // Compute time of one frame, milliseconds.
  void computeTime(double ms);
  // One input frame rejected (bad input), with the reason.
  void rejected(const std::string& reason);
  // Where the input synchronisation's statistics come from (called at each report).
  void setSyncSource(std::function<SyncStatistics()> source);
  // Adds a "backend" status with the matching backend's level, summary and values (the FPGA
  // backend: on the device / on the fallback, faults, modelled hardware frame rate).
  void setBackendSource(std::function<BackendStatus()> source);

 private:
  void report(diagnostic_updater::DiagnosticStatusWrapper& status);
  void reportBackend(diagnostic_updater::DiagnosticStatusWrapper& status);

  double min_rate_ = 1.0;
  double max_rate_ = 1000.0;
  std::unique_ptr<diagnostic_updater::Updater> updater_;
  std::unique_ptr<diagnostic_updater::FrequencyStatus> rate_;
  ros::Timer timer_;

  std::mutex mutex_;
  double last_ms_ = 0.0, total_ms_ = 0.0, max_ms_ = 0.0;
  long frames_ = 0;
  long rejected_ = 0, rejected_reported_ = 0;
  std::string last_rejection_;
  std::function<SyncStatistics()> sync_source_;
  std::function<BackendStatus()> backend_source_;
  long unpaired_reported_ = 0, resets_reported_ = 0;
};

}  // namespace embedded_stereo
