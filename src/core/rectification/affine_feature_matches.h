// Feature correspondences between the left and right views for the affine self-calibration
// (private to src/core/rectification): detection, Hamming matching, the plausibility gate.
#pragma once

#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "embedded_stereo/core/rectification/affine_estimation.h"
#include "embedded_stereo/core/status.h"

namespace embedded_stereo {
namespace affine_internal {

// One matched feature: its position in the left and the (raw) right view, pixels, and the
// reference disparity at the left position (NaN when none is known).
struct FeatureMatch {
  cv::Point2d left, right;
  double reference_disparity;
};

// 8-bit grey of a mono8 / bgr8 / bgra8 / mono16 (scaled by 1/256) image.
Status greyForFeatures(const cv::Mat& image, const char* what, cv::Mat* grey);

// Detects `options.features` in both views (the strongest options.max_features of each) and
// matches their descriptors by brute-force Hamming distance among the plausible pairs of a
// nearly rectified rig only: |y_left - y_right| at most 10% of the image height and
// -slack <= x_left - x_right <= max_disparity, slack 3% of the width (roll moves x by up to
// that much at the top and bottom). A match is the mutual best (cross-check) and passes Lowe's
// ratio test against the left feature's second-best plausible candidate when
// options.match_ratio > 0. Each is then refined to a fraction of a pixel (Lucas-Kanade
// translation of a 15x15 window of the left view in the right view) and dropped if that fails
// (no texture in both directions, no convergence, moved beyond 3 px, windows not alike):
// feature positions alone are whole pixels (ORB's coarser pyramid levels worse), too coarse
// for 0.05 degrees of roll. Appends the refined matches to `matches`; `*found` = the matches
// before refinement.
Status matchPair(const cv::Mat& left_grey, const cv::Mat& right_grey, const cv::Mat& reference,
                 const AffineEstimationOptions& options, std::vector<FeatureMatch>* matches,
                 int* found);

}  // namespace affine_internal
}  // namespace embedded_stereo
