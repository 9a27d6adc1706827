// The refusal rule shared by the nodelets' dynamic_reconfigure callbacks: parameters whose
// options fail core validation are refused with the reason and the last valid config is pushed
// back; at start-up, with nothing to keep, the nodelet outputs nothing until valid parameters
// arrive (falling back to defaults would also reset the valid values given with the bad one).
#pragma once

#include <string>

#include "embedded_stereo/core/status.h"

namespace embedded_stereo {

template <typename Config>
class ConfigGuard {
 public:
  // Records the outcome of applying `config` (what: e.g. "matching parameters"). Returns "" if
  // accepted; otherwise the message to log, and `config` is set back to the last valid one.
  std::string update(Config* config, const Status& applied, const std::string& what) {
    if (applied.ok()) {
      last_valid_ = *config;
      valid_ = true;
      error_.clear();
      return "";
    }
    if (valid_) {
      *config = last_valid_;  // pushed back to the parameter server and clients
      return what + " refused: " + applied.message() + "; keeping the previous ones";
    }
    error_ = applied.message();
    return what + " refused: " + error_ + "; no output until they are fixed";
  }

  // Whether a valid config was ever accepted, and why the start-up one was refused.
  bool valid() const { return valid_; }
  const std::string& error() const { return error_; }

 private:
  Config last_valid_ = Config::__getDefault__();
  bool valid_ = false;
  std::string error_;
};

}  // namespace embedded_stereo
