// The make_stereo_bag command: image pairs + calibration YAMLs -> a stereo rosbag.
#pragma once

#include <iostream>
#include <string>

namespace embedded_stereo {
namespace tools {

// Usage text of make_stereo_bag.
std::string makeStereoBagUsage();

// Runs `make_stereo_bag argv[1..]`; returns kExitOk, kExitFailure or kExitBadUsage
// (stereo_match.h).
int runMakeStereoBag(int argc, const char* const* argv, std::ostream& out = std::cout,
                     std::ostream& err = std::cerr);

}  // namespace tools
}  // namespace embedded_stereo
