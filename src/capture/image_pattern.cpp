#include "embedded_stereo/capture/image_pattern.h"

#include <glob.h>
#include <sys/stat.h>

#include <algorithm>
#include <cstdio>
#include <regex>

namespace embedded_stereo {
namespace {

bool isFile(const std::string& path) {
  struct stat st {};
  return ::stat(path.c_str(), &st) == 0 && S_ISREG(st.st_mode);
}

}  // namespace

Status expandImagePattern(const std::string& pattern, int start_index, std::vector<std::string>* paths) {
  paths->clear();
  if (pattern.empty()) return Status::Error("image pattern is empty");
  // printf conversions other than "%%"; exactly one integer conversion allowed.
  static const std::regex kConversion("%[-+ #0]*[0-9]*[a-zA-Z]");
  const std::string without_percent = std::regex_replace(pattern, std::regex("%%"), "");
  const auto begin = std::sregex_iterator(without_percent.begin(), without_percent.end(), kConversion);
  const long conversions = std::distance(begin, std::sregex_iterator());
  if (conversions > 0) {
    const std::string conversion = begin->str();
    const char type = conversion.back();
    if (conversions > 1 || (type != 'd' && type != 'i' && type != 'u')) {
      return Status::Error("image pattern '" + pattern +
                           "': use one integer conversion such as %04d (or a glob)");
    }
    if (start_index < 0) return Status::Error("start_index " + std::to_string(start_index) + " is negative");
    std::vector<char> name(pattern.size() + 64);
    for (long index = start_index;; ++index) {
      std::snprintf(name.data(), name.size(), pattern.c_str(), int(index));
      if (!isFile(name.data())) break;
      paths->emplace_back(name.data());
    }
    if (paths->empty()) {
      std::snprintf(name.data(), name.size(), pattern.c_str(), start_index);
      return Status::Error("image pattern '" + pattern + "': no file " + name.data());
    }
    return Status::Ok();
  }
  glob_t matches{};
  const int result = ::glob(pattern.c_str(), 0, nullptr, &matches);
  if (result == 0) {
    for (size_t i = 0; i < matches.gl_pathc; ++i) {
      if (isFile(matches.gl_pathv[i])) paths->emplace_back(matches.gl_pathv[i]);
    }
  }
  globfree(&matches);
  std::sort(paths->begin(), paths->end());
  if (paths->empty()) return Status::Error("image pattern '" + pattern + "' matches no file");
  return Status::Ok();
}

}  // namespace embedded_stereo
