// Strict scalar parsing of option values (stereo_options.h).
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <limits>

#include "embedded_stereo/tools/stereo_options.h"

namespace embedded_stereo {
namespace tools {
namespace {

std::string trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t\r\n");
  if (b == std::string::npos) return "";
  const auto e = s.find_last_not_of(" \t\r\n");
  return s.substr(b, e - b + 1);
}

}  // namespace

Status parseBool(const std::string& name, const std::string& text, bool* out) {
  if (text == "true" || text == "True" || text == "TRUE") {
    *out = true;
    return Status::Ok();
  }
  if (text == "false" || text == "False" || text == "FALSE") {
    *out = false;
    return Status::Ok();
  }
  return Status::Error(name + ": '" + text + "' is not a boolean (use true or false)");
}

Status parseInt(const std::string& name, const std::string& text, int* out) {
  const std::string t = trim(text);
  errno = 0;
  char* end = nullptr;
  const long v = std::strtol(t.c_str(), &end, 10);
  if (t.empty() || *end != '\0') {
    return Status::Error(name + ": '" + text + "' is not an integer");
  }
  if (errno == ERANGE || v < std::numeric_limits<int>::min() || v > std::numeric_limits<int>::max()) {
    return Status::Error(name + ": '" + text + "' is out of the integer range");
  }
  *out = static_cast<int>(v);
  return Status::Ok();
}

Status parseDouble(const std::string& name, const std::string& text, double* out) {
  const std::string t = trim(text);
  char* end = nullptr;
  const double v = std::strtod(t.c_str(), &end);
  if (t.empty() || *end != '\0' || !std::isfinite(v)) {
    return Status::Error(name + ": '" + text + "' is not a finite number");
  }
  *out = v;
  return Status::Ok();
}

}  // namespace tools
}  // namespace embedded_stereo
