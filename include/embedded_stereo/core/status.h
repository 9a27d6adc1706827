// Result of an operation that can fail on bad input: ok, or a message naming the problem.
#pragma once

#include <string>
#include <utility>

namespace embedded_stereo {

// A cheap success/failure value. Core functions never throw on bad input; they return a
// Status whose message says what is wrong in words a ROS user can act on.
class Status {
 public:
  Status() = default;
  static Status Ok() { return Status(); }
  static Status Error(std::string message) { return Status(std::move(message)); }

  bool ok() const { return message_.empty(); }
  const std::string& message() const { return message_; }
  explicit operator bool() const { return ok(); }

 private:
  explicit Status(std::string message) : message_(message.empty() ? "error" : std::move(message)) {}
  std::string message_;
};

}  // namespace embedded_stereo
