// The files of an image sequence named by a glob or a printf pattern.
#pragma once

#include <string>
#include <vector>

#include "embedded_stereo/core/status.h"

namespace embedded_stereo {

// A pattern with one printf integer conversion ("left%04d.png", also %d, %5d, %i): the files
// from `start_index` on while they exist. Otherwise a glob ("/data/left*.png"): the matching
// files sorted by name. An error when nothing matches or the pattern has more than one
// conversion.
Status expandImagePattern(const std::string& pattern, int start_index, std::vector<std::string>* paths);

}  // namespace embedded_stereo
