// Self-calibration of the affine correction: from one or more stereo pairs, features (ORB or
// AKAZE) matched between left and right, and roll / ty (and optionally scale) fitted robustly
// (RANSAC, then least squares on the inliers, Eigen) so that matched points share a row. tx
// does not move points between rows, so rows cannot determine it: it stays 0 unless a
// reference disparity (e.g. ground truth, or a previous good disparity map) is given per pair,
// then tx makes the matched points' disparities agree with it (median).
// Also detects when an affine correction is not enough: vertical residuals that depend on the
// image position (pitch, yaw, different lenses) -> recommend `calibrated` mode.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "embedded_stereo/core/rectification/affine_correction.h"
#include "embedded_stereo/core/status.h"

namespace embedded_stereo {

struct AffineEstimationPair {
  cv::Mat left, right;            // grey or colour, same size for all pairs
  cv::Mat reference_disparity;    // optional, CV_32F, left view, <= 0 or NaN = unknown
};

struct AffineEstimationOptions {
  std::string features = "orb";   // "orb" or "akaze"
  int max_features = 5000;        // per image
  bool fit_scale = false;
  double ransac_threshold = 1.0;  // pixels, vertical residual of an inlier
  int ransac_iterations = 2000;
  uint64_t seed = 1;
  // Largest disparity a match may have (pixels, |x_left - x_right|); <= 0: a quarter of the width.
  double max_disparity = 0.0;
  // Position-dependent vertical residual (pixels, spread of the fitted residual surface over
  // the image) beyond which affine correction is called insufficient.
  double insufficiency_threshold = 0.5;
};

// Vertical misalignment |y_left - y_right| of matched points, pixels.
struct VerticalMisalignment {
  double median = 0.0;
  double p95 = 0.0;
  int points = 0;
};

struct AffineEstimate {
  AffineCorrection correction;
  VerticalMisalignment before, after;  // over the inliers of the fit
  int matches = 0, inliers = 0;
  bool tx_from_reference = false;
  // Spread (pixels) of the vertical residual surface left after the affine fit (a quadratic
  // in x and y fitted to the inliers' residuals): what pitch / yaw / lens differences leave.
  double position_dependence = 0.0;
  bool sufficient = true;
  std::string diagnosis;               // words for the user, e.g. the recommendation
};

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
