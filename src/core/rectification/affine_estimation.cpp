// Self-calibration of the affine correction (see affine_estimation.h): matches from every
// pair pooled, the row model fitted robustly (affine_row_fit.h), tx from the reference
// disparity, and the check for position-dependent residuals.
#include "embedded_stereo/core/rectification/affine_estimation.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include <Eigen/Dense>

#include "affine_feature_matches.h"
#include "affine_row_fit.h"

namespace embedded_stereo {
namespace {

using affine_internal::FeatureMatch;
using affine_internal::RowModel;

constexpr double kPi = 3.14159265358979323846;
constexpr int kSurfaceRounds = 5;  // re-selections of the residual surface's matches
constexpr int kSurfaceGrid = 9;    // grid points per side where the surface is evaluated

std::string sizeText(const cv::Size& s) { return std::to_string(s.width) + "x" + std::to_string(s.height); }

Status checkOptions(const AffineEstimationOptions& o) {
  if (o.features != "orb" && o.features != "akaze") {
    return Status::Error("affine estimation: features '" + o.features + "' is not orb or akaze");
  }
  if (o.max_features < 10 || o.max_features > 100000) {
    return Status::Error("affine estimation: max_features " + std::to_string(o.max_features) + " is outside 10..100000");
  }
  if (!(o.match_ratio >= 0 && o.match_ratio < 1)) return Status::Error("affine estimation: match_ratio must be in [0, 1)");
  if (!(o.ransac_threshold > 0) || !std::isfinite(o.ransac_threshold)) {
    return Status::Error("affine estimation: ransac_threshold must be a positive number of pixels");
  }
  if (o.ransac_iterations < 1) return Status::Error("affine estimation: ransac_iterations must be at least 1");
  if (!std::isfinite(o.max_disparity)) return Status::Error("affine estimation: max_disparity is not finite");
  if (!(o.insufficiency_threshold > 0) || !std::isfinite(o.insufficiency_threshold)) {
    return Status::Error("affine estimation: insufficiency_threshold must be a positive number of pixels");
  }
  return Status::Ok();
}

Status checkPairs(const std::vector<AffineEstimationPair>& pairs) {
  if (pairs.empty()) return Status::Error("affine estimation: no stereo pair given");
  const cv::Size size = pairs[0].left.size();
  for (size_t i = 0; i < pairs.size(); ++i) {
    const AffineEstimationPair& p = pairs[i];
    const std::string which = "pair " + std::to_string(i + 1);
    if (p.left.empty() || p.right.empty()) return Status::Error("affine estimation: " + which + " has an empty image");
    if (p.left.size() != p.right.size()) {
      return Status::Error("affine estimation: " + which + ": left is " + sizeText(p.left.size()) +
                           " but right is " + sizeText(p.right.size()) + " (both views must have one size)");
    }
    if (p.left.size() != size) {
      return Status::Error("affine estimation: " + which + " is " + sizeText(p.left.size()) +
                           " but pair 1 is " + sizeText(size) + " (one correction needs one image size)");
    }
    if (size.width < 32 || size.height < 32) {
      return Status::Error("affine estimation: images of " + sizeText(size) + " are too small (32x32 at least)");
    }
    if (!p.reference_disparity.empty()) {
      if (p.reference_disparity.type() != CV_32FC1 || p.reference_disparity.size() != size) {
        return Status::Error("affine estimation: " + which + ": the reference disparity must be CV_32FC1 of " +
                             sizeText(size) + ", got " + cv::typeToString(p.reference_disparity.type()) +
                             " of " + sizeText(p.reference_disparity.size()));
      }
    }
  }
  return Status::Ok();
}

double quantile(std::vector<double> values, double q) {
  if (values.empty()) return 0.0;
  std::sort(values.begin(), values.end());
  const double position = q * (values.size() - 1);
  const size_t below = static_cast<size_t>(std::floor(position));
  const size_t above = std::min(below + 1, values.size() - 1);
  return values[below] + (position - below) * (values[above] - values[below]);
}

VerticalMisalignment summarize(const std::vector<double>& absolute) {
  VerticalMisalignment m;
  m.median = quantile(absolute, 0.5);
  m.p95 = quantile(absolute, 0.95);
  m.points = static_cast<int>(absolute.size());
  return m;
}

struct SurfaceTerms {
  double t[6];
};
SurfaceTerms surfaceTerms(const cv::Point2d& p, const cv::Size& size) {
  const double xn = (p.x - (size.width - 1) * 0.5) / (size.width * 0.5);
  const double yn = (p.y - (size.height - 1) * 0.5) / (size.height * 0.5);
  return {{1.0, xn, yn, xn * xn, xn * yn, yn * yn}};
}

// The quadratic residual surface (see AffineEstimate::position_dependence); false if it
// cannot be fitted (too few matches).
bool fitResidualSurface(const std::vector<FeatureMatch>& matches, const std::vector<char>& inliers,
                        const RowModel& model, const cv::Point2d& centre, const cv::Size& size,
                        double threshold, double coefficients[6]) {
  const int n = static_cast<int>(matches.size());
  std::vector<double> residual(n);
  for (int i = 0; i < n; ++i) residual[i] = affine_internal::rowResidual(model, centre, matches[i]);
  std::vector<char> use = inliers;
  Eigen::Matrix<double, 6, 1> c = Eigen::Matrix<double, 6, 1>::Zero();
  for (int round = 0; round < kSurfaceRounds; ++round) {
    Eigen::Matrix<double, 6, 6> ata = Eigen::Matrix<double, 6, 6>::Zero();
    Eigen::Matrix<double, 6, 1> atb = Eigen::Matrix<double, 6, 1>::Zero();
    int count = 0;
    for (int i = 0; i < n; ++i) {
      if (!use[i]) continue;
      const SurfaceTerms s = surfaceTerms(matches[i].left, size);
      const Eigen::Map<const Eigen::Matrix<double, 6, 1>> row(s.t);
      ata += row * row.transpose();
      atb += row * residual[i];
      ++count;
    }
    if (count < 12) return false;
    const Eigen::Matrix<double, 6, 1> next = ata.ldlt().solve(atb);
    if (!next.allFinite()) return false;
    c = next;
    for (int i = 0; i < n; ++i) {
      const SurfaceTerms s = surfaceTerms(matches[i].left, size);
      const double fitted = Eigen::Map<const Eigen::Matrix<double, 6, 1>>(s.t).dot(c);
      use[i] = std::abs(residual[i] - fitted) < threshold;
    }
  }
  for (int k = 0; k < 6; ++k) coefficients[k] = c(k);
  return true;
}

double surfaceSpread(const double c[6]) {
  double lo = INFINITY, hi = -INFINITY;
  for (int i = 0; i < kSurfaceGrid; ++i) {
    for (int j = 0; j < kSurfaceGrid; ++j) {
      const double xn = -1.0 + 2.0 * i / (kSurfaceGrid - 1), yn = -1.0 + 2.0 * j / (kSurfaceGrid - 1);
      const double v = c[1] * xn + c[2] * yn + c[3] * xn * xn + c[4] * xn * yn + c[5] * yn * yn;
      lo = std::min(lo, v);
      hi = std::max(hi, v);
    }
  }
  return hi - lo;
}

// Words for the user about the residual surface.
std::string diagnose(const AffineEstimate& e, const AffineEstimationOptions& o) {
  std::ostringstream text;
  text.precision(2);
  text << std::fixed;
  if (e.sufficient) {
    text << "affine correction is sufficient: the vertical residual varies by " << e.position_dependence
         << " px across the image (threshold " << o.insufficiency_threshold << " px)";
    return text.str();
  }
  const double* c = e.residual_surface;
  // Each term's swing over the image: linear terms 2|c|, x^2 and y^2 |c|, xy 2|c|.
  const double yaw = 2 * std::abs(c[4]), pitch = std::abs(c[5]), lens = std::abs(c[3]);
  const double scale = 2 * std::abs(c[2]);
  text << "affine correction is NOT sufficient: after the affine fit the vertical residual still varies by "
       << e.position_dependence << " px across the image (threshold " << o.insufficiency_threshold << " px)";
  if (!o.fit_scale && scale >= std::max({yaw, pitch, lens})) {
    text << ", mostly growing with y as a focal-length difference does: try fitting the scale (--fit-scale);"
         << " if that does not help,";
  } else if (yaw >= pitch && yaw >= lens) {
    text << ", mostly growing towards the corners (x*y) as a relative yaw of the cameras does;";
  } else if (pitch >= lens) {
    text << ", mostly growing towards the top and bottom (y^2) as a relative pitch of the cameras does;";
  } else {
    text << ", mostly growing towards the left and right (x^2) as pitch or a lens difference does;";
  }
  text << " the rig has pitch / yaw (or lens) differences that a roll and shift cannot remove."
       << " Use the rectify nodelet's `calibrated` mode with a full stereo calibration"
       << " (ROS camera_calibration's cameracalibrator.py, or cv::stereoCalibrate) instead.";
  return text.str();
}

}  // namespace

Status estimateAffineCorrection(const std::vector<AffineEstimationPair>& pairs,
                                const AffineEstimationOptions& options, AffineEstimate* estimate) {
  if (estimate == nullptr) return Status::Error("affine estimation: no output given");
  Status s = checkOptions(options);
  if (!s.ok()) return s;
  s = checkPairs(pairs);
  if (!s.ok()) return s;
  const cv::Size size = pairs[0].left.size();

  std::vector<FeatureMatch> matches;
  int found = 0;
  for (size_t i = 0; i < pairs.size(); ++i) {
    cv::Mat left, right;
    s = affine_internal::greyForFeatures(pairs[i].left, "left", &left);
    if (s.ok()) s = affine_internal::greyForFeatures(pairs[i].right, "right", &right);
    int pair_found = 0;
    if (s.ok()) s = affine_internal::matchPair(left, right, pairs[i].reference_disparity, options, &matches, &pair_found);
    if (!s.ok()) return Status::Error("pair " + std::to_string(i + 1) + ": " + s.message());
    found += pair_found;
  }
  const int plausible = static_cast<int>(matches.size());
  const std::string advice =
      "; give more pairs, textured scenes that fill the image, or more features (max_features)";
  if (plausible < kMinAffineMatches) {
    return Status::Error("affine estimation: only " + std::to_string(plausible) + " plausible matches (of " +
                         std::to_string(found) + " feature matches) between left and right, " +
                         std::to_string(kMinAffineMatches) + " needed" + advice);
  }

  const AffineCorrection centre_only;
  const cv::Point2d centre = affineCentre(centre_only, size);
  RowModel model;
  std::vector<char> inliers;
  if (!affine_internal::robustRowFit(matches, centre, options.fit_scale, options.ransac_threshold,
                                     options.ransac_iterations, options.seed, kMinAffineMatches,
                                     &model, &inliers)) {
    return Status::Error("affine estimation: the " + std::to_string(plausible) +
                         " plausible matches agree on no roll / ty with at least " +
                         std::to_string(kMinAffineMatches) + " inliers within " +
                         std::to_string(options.ransac_threshold) + " px" + advice +
                         " (or the misalignment is beyond 15 degrees roll, 10% of the height)");
  }

  AffineEstimate e;
  e.correction.roll_degrees = model.roll * 180.0 / kPi;
  e.correction.scale = options.fit_scale ? model.scale : 1.0;
  e.correction.ty = model.ty;
  e.matches = plausible;
  e.inliers = static_cast<int>(std::count(inliers.begin(), inliers.end(), 1));

  // tx: the median of x_left - reference - x_right' over inliers with a known reference.
  std::vector<double> tx_samples;
  const double sn = std::sin(model.roll), cs = std::cos(model.roll);
  for (size_t i = 0; i < matches.size(); ++i) {
    if (!inliers[i] || !std::isfinite(matches[i].reference_disparity)) continue;
    const double u = matches[i].right.x - centre.x, v = matches[i].right.y - centre.y;
    const double corrected_x = e.correction.scale * (cs * u - sn * v) + centre.x;
    tx_samples.push_back(matches[i].left.x - matches[i].reference_disparity - corrected_x);
  }
  e.reference_points = static_cast<int>(tx_samples.size());
  if (!tx_samples.empty()) {
    e.correction.tx = quantile(tx_samples, 0.5);
    e.tx_from_reference = true;
  }
  s = checkAffineCorrection(e.correction, size);
  if (!s.ok()) return Status::Error("affine estimation: the estimate is implausible: " + s.message());

  std::vector<double> before, after;
  for (size_t i = 0; i < matches.size(); ++i) {
    if (!inliers[i]) continue;
    before.push_back(std::abs(matches[i].left.y - matches[i].right.y));
    after.push_back(std::abs(affine_internal::rowResidual(model, centre, matches[i])));
  }
  e.before = summarize(before);
  e.after = summarize(after);

  if (!fitResidualSurface(matches, inliers, model, centre, size, options.ransac_threshold,
                          e.residual_surface)) {
    return Status::Error("affine estimation: too few inliers to check the residual for position dependence" + advice);
  }
  e.position_dependence = surfaceSpread(e.residual_surface);
  e.sufficient = e.position_dependence <= options.insufficiency_threshold;
  e.diagnosis = diagnose(e, options);
  *estimate = e;
  return Status::Ok();
}

VerticalMisalignment verticalMisalignment(const std::vector<cv::Point2f>& left,
                                          const std::vector<cv::Point2f>& right,
                                          const AffineCorrection& correction, const cv::Size& size) {
  const cv::Matx23d m = affineForwardMatrix(correction, size);
  std::vector<double> absolute;
  const size_t n = std::min(left.size(), right.size());
  absolute.reserve(n);
  for (size_t i = 0; i < n; ++i) {
    const double y = m(1, 0) * right[i].x + m(1, 1) * right[i].y + m(1, 2);
    absolute.push_back(std::abs(left[i].y - y));
  }
  return summarize(absolute);
}

}  // namespace embedded_stereo
