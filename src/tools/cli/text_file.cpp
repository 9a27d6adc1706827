#include "embedded_stereo/tools/text_file.h"

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <sstream>

#include <sys/stat.h>

namespace embedded_stereo {
namespace tools {

Status readTextFile(const std::string& path, const std::string& what, std::string* text) {
  struct stat info;
  if (::stat(path.c_str(), &info) != 0) {
    return Status::Error("cannot read " + what + " '" + path + "': " + std::strerror(errno));
  }
  if (S_ISDIR(info.st_mode)) {
    return Status::Error(what + " '" + path + "' is a directory, not a file");
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) return Status::Error("cannot read " + what + " '" + path + "'");
  std::stringstream buffer;
  buffer << in.rdbuf();
  if (in.bad()) return Status::Error("cannot read " + what + " '" + path + "'");
  *text = buffer.str();
  return Status::Ok();
}

Status checkWritableFile(const std::string& path, const std::string& what) {
  struct stat info;
  const bool existed = ::stat(path.c_str(), &info) == 0;
  if (existed && S_ISDIR(info.st_mode)) {
    return Status::Error(what + " '" + path + "' is a directory, not a file");
  }
  {
    std::ofstream probe(path, std::ios::app | std::ios::binary);  // neither truncates nor writes
    if (!probe) {
      return Status::Error("cannot write " + what + " '" + path + "': " + std::strerror(errno));
    }
  }
  if (!existed) std::remove(path.c_str());
  return Status::Ok();
}

}  // namespace tools
}  // namespace embedded_stereo
