// The evaluate command: runs configurations (ours and the OpenCV anchors) on scenes with
// ground truth and writes metrics, plots, images, point clouds and an HTML report; or, with
// --thesis-tables, regenerates docs/thesis_reproduction.md. Kept out of main() for tests.
#pragma once

#include <iostream>
#include <string>

namespace embedded_stereo {
namespace tools {

// Usage text of evaluate.
std::string evaluateUsage();

// Runs `evaluate argv[1..]`; progress on `out`, errors and usage on `err`. Returns kExitOk,
// kExitFailure or kExitBadUsage (stereo_match.h).
int runEvaluate(int argc, const char* const* argv, std::ostream& out = std::cout,
                std::ostream& err = std::cerr);

}  // namespace tools
}  // namespace embedded_stereo
