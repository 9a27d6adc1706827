// Reading and writing the files the tools are given, with errors that name the problem
// (a directory given for a file, an unreadable or unwritable path) instead of silence.
#pragma once

#include <string>

#include "embedded_stereo/core/status.h"

namespace embedded_stereo {
namespace tools {

// Reads the whole regular file `path` into `text`. A directory, a missing or an unreadable
// file is an error naming `what` ("config file") and the path.
Status readTextFile(const std::string& path, const std::string& what, std::string* text);

// Checks, before any work, that `path` can be written as a regular file: not a directory, in
// an existing directory, with permission. A file that did not exist is not left behind.
Status checkWritableFile(const std::string& path, const std::string& what);

}  // namespace tools
}  // namespace embedded_stereo
