// The estimate_affine command: the affine correction of the right camera from stereo pairs
// (image features, see core/rectification/affine_estimation.h), written as the YAML that the
// rectify nodelet's `affine` mode and `stereo_match --affine` read. Kept out of main() so
// that tests call it directly.
#pragma once

#include <iostream>
#include <string>

namespace embedded_stereo {
namespace tools {

// Exit status when the estimate was made and written but an affine correction is not enough
// for the rig (a position-dependent vertical residual, pitch, yaw or lens differences, beyond
// both its own standard error and a size that matters: AffineEstimate::sufficient); besides
// kExitOk, kExitFailure and kExitBadUsage of stereo_match.h.
constexpr int kExitAffineInsufficient = 3;

// Usage text of estimate_affine.
std::string estimateAffineUsage();

// Runs `estimate_affine argv[1..]`: the report on `out`, errors and usage on `err`. Returns
// kExitOk, kExitFailure (unreadable input, different sizes, too few matches, write error),
// kExitBadUsage (bad arguments) or kExitAffineInsufficient (file written all the same).
int runEstimateAffine(int argc, const char* const* argv, std::ostream& out = std::cout,
                      std::ostream& err = std::cerr);

}  // namespace tools
}  // namespace embedded_stereo
