// The row model of the affine self-calibration (private to src/core/rectification): which
// roll, scale and ty make matched points share a row, fitted robustly.
//
// With u = x_right - cx, v = y_right - cy (cx, cy the correction's centre), the corrected
// right row is  y' = s (sin(roll) u + cos(roll) v) + cy + ty  and the residual of a match is
// r = y_left - y'. The fit minimizes sum r^2 by Gauss-Newton over (roll, ty), or (roll, s, ty)
// with fit_scale, started from the linear solution of y_left - cy = a u + b v + ty (a = s sin,
// b = s cos; without fit_scale b = 1, i.e. cos(roll) ~ 1 only for the start), and iterated
// until the step is negligible, so the result is the exact least-squares roll with s = 1.
// RANSAC draws minimal samples (2 matches without scale, 3 with) from a seeded generator.
#pragma once

#include <cstdint>
#include <vector>

#include <opencv2/core.hpp>

#include "affine_feature_matches.h"

namespace embedded_stereo {
namespace affine_internal {

struct RowModel {
  double roll = 0.0;  // radians
  double scale = 1.0;
  double ty = 0.0;
};

// Residual y_left - y' of one match under `model` about `centre`.
double rowResidual(const RowModel& model, const cv::Point2d& centre, const FeatureMatch& match);

// Least squares over the matches with `use` set; false when degenerate (too few matches or
// no spread in x, resp. y with fit_scale).
bool fitRows(const std::vector<FeatureMatch>& matches, const std::vector<char>& use,
             const cv::Point2d& centre, bool fit_scale, RowModel* model);

// RANSAC (MSAC scoring: sum of min(r^2, threshold^2)) then least squares on the inliers,
// twice (refit, re-select). `inliers` marks the final inliers. False when no sample gave a
// model or fewer than `min_inliers` remain.
bool robustRowFit(const std::vector<FeatureMatch>& matches, const cv::Point2d& centre,
                  bool fit_scale, double threshold, int iterations, uint64_t seed,
                  int min_inliers, RowModel* model, std::vector<char>* inliers);

}  // namespace affine_internal
}  // namespace embedded_stereo
