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
// image position (pitch, yaw, different lenses) beyond what the matches' own uncertainty
// explains -> recommend `calibrated` mode.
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
  // When affine correction is called insufficient (see AffineEstimate::position_terms): a
  // position-dependent term of the residual surface (pitch y^2, yaw x*y, lens x^2; the scale
  // term y without fit_scale) counts when its swing over the image is both
  //   - at least insufficiency_significance times its own standard error (it is real, not the
  //     matches' noise or a surface extrapolated from matches that cover the image unevenly),
  //   - and at least insufficiency_threshold pixels (it matters for matching rows).
  // Affine correction is insufficient when any term counts. Measured (affine_insufficiency_test):
  // rectified pairs only rolled (+-3 degrees) and shifted (+-5 px) reach 3.6 standard errors at
  // most among terms of 0.4 px or more (some Middlebury, ETH3D and KITTI pairs leave 0.3-0.4 px
  // and, where matches are few or uneven, 1-3 px of swing of their own); 0.5 degrees of pitch or
  // yaw (focal length = width) on pairs of 480x360 to 641x555 pixels leave 0.5-2.3 px at 5.9
  // standard errors or more. A pitch of p radians leaves a y^2 swing of about p h^2 / (4 f)
  // pixels, a yaw of p one of p w h / (2 f) in x*y (f the focal length in pixels): with f = w,
  // 0.5 degrees of pitch is 0.68 px at 450x375 but 0.47 px at 384x288, where it is not told
  // from what the rectified pairs themselves leave.
  double insufficiency_threshold = 0.4;     // pixels, > 0
  double insufficiency_significance = 5.0;  // standard errors, > 0
};

// The fewest plausible matches (over all pairs) an estimate is made from.
constexpr int kMinAffineMatches = 30;

// Vertical misalignment |y_left - y_right| of matched points, pixels.
struct VerticalMisalignment {
  double median = 0.0;
  double p95 = 0.0;
  int points = 0;
};

// One position-dependent term of the residual surface (see AffineEstimate), judged against its
// own uncertainty.
struct ResidualSurfaceTerm {
  std::string name;            // e.g. "pitch (y^2)"
  int index = 0;               // into AffineEstimate::residual_surface
  // How much the term changes the vertical residual across the image (pixels): 2 |c| for the
  // terms in y and x*y (from -1 to 1), |c| for x^2 and y^2 (from 0 to 1).
  double swing = 0.0;
  double standard_error = 0.0;  // of swing, pixels (see AffineEstimate::residual_surface_se)
  double significance = 0.0;    // swing / standard_error
  bool counts = false;          // significant and large enough (AffineEstimationOptions)
};

struct AffineEstimate {
  AffineCorrection correction;
  VerticalMisalignment before, after;  // over the inliers of the fit
  int matches = 0, inliers = 0;        // plausible matches over all pairs, inliers of the fit
  bool tx_from_reference = false;
  int reference_points = 0;            // inliers with a known reference disparity (for tx)
  // The vertical residual surface left after the affine fit: a quadratic in normalized x, y
  //   r(xn, yn) = c0 + c1 xn + c2 yn + c3 xn^2 + c4 xn yn + c5 yn^2   (pixels),
  // xn = (x - cx) / (w / 2), yn = (y - cy) / (h / 2), left-view positions, fitted by least
  // squares to the residuals, starting from the affine inliers and re-selecting the matches
  // within ransac_threshold of affine + quadratic a few times, so the surface can follow a
  // residual that grows towards the corners (yaw) or edges (pitch).
  double residual_surface[6] = {0, 0, 0, 0, 0, 0};
  // The coefficients' standard errors (pixels): the larger of the ordinary least-squares one
  // (surface_sigma^2 (A^T A)^-1) and a jackknife over the cells of an 8x8 grid over the image
  // (the surface refitted with each cell's matches left out), which also sees errors shared by
  // nearby matches and terms that rest on a few cells. Large where few matches, or matches
  // covering the image unevenly, determine a term; infinite where the matches occupy fewer
  // than 7 cells or one cell alone determines the surface.
  double residual_surface_se[6] = {0, 0, 0, 0, 0, 0};
  int surface_points = 0;              // matches the surface was fitted to
  int surface_cells = 0;               // cells of the 8x8 grid holding them
  double surface_sigma = 0.0;          // pixels, RMS of the matches' residual from the surface
  // Spread (pixels, max - min over a 9x9 grid covering the image, corners and centre
  // included) of the surface without c0: descriptive only, not the decision (it grows with
  // the matches' noise and uneven coverage as well as with pitch, yaw and lens differences).
  double position_dependence = 0.0;
  // The terms that affine correction cannot remove: scale (y, only without fit_scale),
  // lens (x^2), yaw (x*y), pitch (y^2); `sufficient` is false when any counts.
  std::vector<ResidualSurfaceTerm> position_terms;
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
