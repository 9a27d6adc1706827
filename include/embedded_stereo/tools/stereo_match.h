// The stereo_match command: runs the core (CpuBackend + ConfidenceFilter) on an image pair
// from files. Kept out of main() so that tests call it directly.
#pragma once

#include <iostream>
#include <string>

namespace embedded_stereo {
namespace tools {

// Exit codes of the command-line tools.
constexpr int kExitOk = 0;
constexpr int kExitFailure = 1;    // the run failed: unreadable image, matching error, write error
constexpr int kExitBadUsage = 2;   // bad arguments (usage text printed on `err`)

// Usage text of stereo_match (lists every option of the table).
std::string stereoMatchUsage();

// Runs `stereo_match argv[1..]`: results on `out`, errors and usage on `err`.
// Returns kExitOk, kExitFailure or kExitBadUsage.
int runStereoMatch(int argc, const char* const* argv, std::ostream& out = std::cout,
                   std::ostream& err = std::cerr);

}  // namespace tools
}  // namespace embedded_stereo
