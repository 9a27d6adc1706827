// Self-calibration of the affine correction: from one or more stereo pairs, features (ORB or
// AKAZE) matched between left and right (Hamming, mutual best + ratio test, among plausible
// pairs of a nearly rectified rig only), each match refined to a fraction of a pixel
// (Lucas-Kanade on a 15x15 window), and roll / ty (and optionally scale) fitted robustly so
// that matched points share a row: RANSAC on minimal samples (2 matches, 3 with scale), then
// least squares on the inliers. The model y' = s (sin(roll) u + cos(roll) v) + cy + ty is
// fitted exactly (Gauss-Newton, Eigen) from the linear solution for a = s sin, b = s cos;
// without fit_scale s is held at 1 (not merely b ~ 1). tx does not move points between rows,
// so rows cannot determine it: it stays 0 unless a reference disparity (e.g. ground truth,
// or a previous good disparity map) is given per pair, then tx makes the matched points'
// disparities agree with it (median; the reference's own bias goes into tx).
// Also detects when an affine correction is not enough: vertical residuals that depend on the
// image position (pitch, yaw, different lenses) -> recommend `calibrated` mode.
// Seeded and deterministic: equal inputs and options give equal estimates.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "embedded_stereo/core/rectification/affine_correction.h"
#include "embedded_stereo/core/status.h"

namespace embedded_stereo {

struct AffineEstimationPair {
  cv::Mat left, right;            // mono8, bgr8, bgra8 or mono16; one size for all pairs
  cv::Mat reference_disparity;    // optional, CV_32F, left view, <= 0 or NaN = unknown
};

struct AffineEstimationOptions {
  std::string features = "orb";   // "orb" or "akaze"
  int max_features = 5000;        // per image, the strongest kept; 10..100000
  // Lowe's ratio test on top of the mutual-best (cross-check) match: the best Hamming distance
  // must be below match_ratio times the second best; 0 = cross-check only. [0, 1).
  double match_ratio = 0.8;
  bool fit_scale = false;
  double ransac_threshold = 1.0;  // pixels, vertical residual of an inlier; > 0
  int ransac_iterations = 2000;   // >= 1
  uint64_t seed = 1;              // of RANSAC's sampling: equal inputs give equal estimates
  // Largest disparity a match may have (pixels, |x_left - x_right|); <= 0: a quarter of the width.
  double max_disparity = 0.0;
  // Position-dependent vertical residual (pixels, spread of the fitted residual surface over
  // the image) beyond which affine correction is called insufficient. 1 px: the rectified
  // Middlebury and Aloe pairs themselves show up to ~0.7 px, a relative yaw of 1 degree
  // some 10 px.
  double insufficiency_threshold = 1.0;  // > 0
};

// The fewest plausible matches (over all pairs) an estimate is made from.
constexpr int kMinAffineMatches = 30;

// Vertical misalignment |y_left - y_right| of matched points, pixels.
struct VerticalMisalignment {
  double median = 0.0;
  double p95 = 0.0;
  int points = 0;
};

struct AffineEstimate {
  AffineCorrection correction;
  VerticalMisalignment before, after;  // over the inliers of the fit
  int matches = 0, inliers = 0;        // plausible matches over all pairs, inliers of the fit
  bool tx_from_reference = false;
  int reference_points = 0;            // inliers with a known reference disparity (for tx)
  // Spread (pixels, max - min over a 9x9 grid covering the image, corners and centre
  // included) of the vertical residual surface left after the affine fit: a quadratic in
  // normalized x, y fitted to the residuals, starting from the affine inliers and re-selecting
  // the matches within ransac_threshold of affine + quadratic a few times, so the surface can
  // follow a residual that grows towards the corners (yaw) or edges (pitch). What pitch, yaw
  // and lens differences leave.
  double position_dependence = 0.0;
  // The fitted residual surface r(xn, yn) = c0 + c1 xn + c2 yn + c3 xn^2 + c4 xn yn + c5 yn^2,
  // xn = (x - cx) / (w / 2), yn = (y - cy) / (h / 2), left-view positions, pixels.
  double residual_surface[6] = {0, 0, 0, 0, 0, 0};
  bool sufficient = true;
  std::string diagnosis;               // words for the user, e.g. the recommendation
};

// Estimates the correction of the right view from `pairs` (all of one size, each left and right
// of the same size; mono8, bgr8, bgra8 or mono16). Refuses empty input, different sizes, bad
// options, and too few matches (fewer than kMinAffineMatches plausible matches or inliers,
// saying how many were found and what to try). `sufficient` false is not an error: the
// estimate is made, the diagnosis recommends `calibrated` mode.
Status estimateAffineCorrection(const std::vector<AffineEstimationPair>& pairs,
                                const AffineEstimationOptions& options, AffineEstimate* estimate);

// The misalignment of given point correspondences after `correction` (for reports and the
// chessboard table: corners instead of features).
VerticalMisalignment verticalMisalignment(const std::vector<cv::Point2f>& left,
                                          const std::vector<cv::Point2f>& right,
                                          const AffineCorrection& correction,
                                          const cv::Size& size);

// A report of the estimate in lines of text (before / after, inliers, diagnosis).
std::string affineEstimateReport(const AffineEstimate& estimate);

}  // namespace embedded_stereo
