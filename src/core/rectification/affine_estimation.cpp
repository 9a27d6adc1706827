// Self-calibration of the affine correction (see affine_estimation.h): matches from every
// pair pooled, the row model fitted robustly (affine_row_fit.h), tx from the reference
// disparity, and the check for position-dependent residuals against their standard errors.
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
constexpr int kMinSurfacePoints = 12;  // matches a residual surface is fitted to, at least
constexpr int kCellGrid = 8;       // cells per side grouping matches for the jackknife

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
  if (!(o.insufficiency_significance > 0) || !std::isfinite(o.insufficiency_significance)) {
    return Status::Error("affine estimation: insufficiency_significance must be a positive number of standard errors");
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

using Vector6 = Eigen::Matrix<double, 6, 1>;
using Matrix6 = Eigen::Matrix<double, 6, 6>;

// The quadratic residual surface and its standard errors (see AffineEstimate); false if it
// cannot be fitted (too few matches, or matches that do not determine a quadratic).
bool fitResidualSurface(const std::vector<FeatureMatch>& matches, const std::vector<char>& inliers,
                        const RowModel& model, const cv::Point2d& centre, const cv::Size& size,
                        double threshold, AffineEstimate* e) {
  const int n = static_cast<int>(matches.size());
  std::vector<double> residual(n);
  std::vector<SurfaceTerms> terms(n);
  for (int i = 0; i < n; ++i) {
    residual[i] = affine_internal::rowResidual(model, centre, matches[i]);
    terms[i] = surfaceTerms(matches[i].left, size);
  }
  const auto row = [&](int i) { return Eigen::Map<const Vector6>(terms[i].t); };
  std::vector<char> use = inliers;
  Vector6 c = Vector6::Zero();
  Matrix6 ata_inverse = Matrix6::Zero();
  Matrix6 ata;
  Vector6 atb;
  int count = 0;
  // kSurfaceRounds fits, each on the matches the previous one selected; the last one on the
  // final selection (so that the statistics below describe exactly the matches fitted: its
  // A^T A and A^T r are the jackknife's totals).
  for (int round = 0; round <= kSurfaceRounds; ++round) {
    ata = Matrix6::Zero();
    atb = Vector6::Zero();
    count = 0;
    for (int i = 0; i < n; ++i) {
      if (!use[i]) continue;
      ata += row(i) * row(i).transpose();
      atb += row(i) * residual[i];
      ++count;
    }
    if (count < kMinSurfacePoints) return false;
    const Eigen::FullPivLU<Matrix6> lu(ata);
    if (!lu.isInvertible()) return false;
    const Vector6 next = lu.solve(atb);
    if (!next.allFinite()) return false;
    c = next;
    ata_inverse = lu.inverse();
    if (round == kSurfaceRounds) break;
    for (int i = 0; i < n; ++i) use[i] = std::abs(residual[i] - row(i).dot(c)) < threshold;
  }

  // Standard errors. Ordinary least squares: sigma^2 (A^T A)^-1, sigma^2 = sum e^2 / (n - 6).
  // Jackknife over the cells of a kCellGrid x kCellGrid grid over the image: the surface
  // refitted with each occupied cell's matches left out (A^T A and A^T r less the cell's part),
  // Var = (G - 1) / G sum (c_-g - mean)(c_-g - mean)^T over the G occupied cells. It sees what
  // the ordinary one does not: errors shared by the matches of one place (one object, one
  // mismatched texture) and terms that rest on a few cells, e.g. a corner far from the rest.
  const int grid_cells = kCellGrid * kCellGrid;
  std::vector<Matrix6> cell_ata(grid_cells, Matrix6::Zero());
  std::vector<Vector6> cell_atb(grid_cells, Vector6::Zero());
  std::vector<int> cell_count(grid_cells, 0);
  double squares = 0;
  for (int i = 0; i < n; ++i) {
    if (!use[i]) continue;
    const double error = residual[i] - row(i).dot(c);
    squares += error * error;
    const int gx = std::min(kCellGrid - 1, std::max(0, static_cast<int>(matches[i].left.x * kCellGrid / size.width)));
    const int gy = std::min(kCellGrid - 1, std::max(0, static_cast<int>(matches[i].left.y * kCellGrid / size.height)));
    const int g = gy * kCellGrid + gx;
    cell_ata[g] += row(i) * row(i).transpose();
    cell_atb[g] += row(i) * residual[i];
    ++cell_count[g];
  }
  const int cells = static_cast<int>(std::count_if(cell_count.begin(), cell_count.end(), [](int k) { return k > 0; }));
  const Matrix6 ols = (squares / (count - 6)) * ata_inverse;
  // Fewer occupied cells than unknowns + 1, or a cell without which the surface is not
  // determined: the terms cannot be judged (infinite standard errors).
  bool determined = cells > 6;
  std::vector<Vector6> leave_out;
  for (int g = 0; g < grid_cells && determined; ++g) {
    if (cell_count[g] == 0) continue;
    const Eigen::FullPivLU<Matrix6> lu(ata - cell_ata[g]);
    if (!lu.isInvertible()) {
      determined = false;
      break;
    }
    leave_out.push_back(lu.solve(atb - cell_atb[g]));
  }
  Matrix6 jackknife = Matrix6::Constant(INFINITY);
  if (determined) {
    Vector6 mean = Vector6::Zero();
    for (const Vector6& v : leave_out) mean += v;
    mean /= static_cast<double>(leave_out.size());
    jackknife = Matrix6::Zero();
    for (const Vector6& v : leave_out) jackknife += (v - mean) * (v - mean).transpose();
    jackknife *= (cells - 1.0) / cells;
  }
  for (int k = 0; k < 6; ++k) {
    e->residual_surface[k] = c(k);
    e->residual_surface_se[k] = std::sqrt(std::max({0.0, ols(k, k), jackknife(k, k)}));
  }
  e->surface_points = count;
  e->surface_cells = cells;
  e->surface_sigma = std::sqrt(squares / count);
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

// The terms affine correction cannot remove, each judged against its standard error and the
// smallest swing that matters (AffineEstimationOptions).
std::vector<ResidualSurfaceTerm> positionTerms(const AffineEstimate& e, const AffineEstimationOptions& o) {
  struct Definition {
    const char* name;
    int index;                     // into residual_surface
    double swing_per_coefficient;  // the term's range over xn, yn in [-1, 1] per unit coefficient
  };
  std::vector<Definition> definitions;
  if (!o.fit_scale) definitions.push_back({"scale (y)", 2, 2.0});
  definitions.push_back({"lens (x^2)", 3, 1.0});
  definitions.push_back({"yaw (x*y)", 4, 2.0});
  definitions.push_back({"pitch (y^2)", 5, 1.0});
  std::vector<ResidualSurfaceTerm> terms;
  for (const Definition& d : definitions) {
    ResidualSurfaceTerm t;
    t.name = d.name;
    t.index = d.index;
    t.swing = d.swing_per_coefficient * std::abs(e.residual_surface[d.index]);
    t.standard_error = d.swing_per_coefficient * e.residual_surface_se[d.index];
    t.significance = t.standard_error > 0 ? t.swing / t.standard_error : (t.swing > 0 ? INFINITY : 0.0);
    t.counts = t.significance >= o.insufficiency_significance && t.swing >= o.insufficiency_threshold;
    terms.push_back(t);
  }
  return terms;
}

std::string fixed(double value, int digits) {
  std::ostringstream text;
  text << std::fixed;
  text.precision(digits);
  text << value;
  return text.str();
}

// "pitch (y^2) 0.72 +- 0.09 px (8.4 standard errors)"
std::string termText(const ResidualSurfaceTerm& t) {
  return t.name + " " + fixed(t.swing, 2) + " +- " + fixed(t.standard_error, 2) + " px (" +
         fixed(t.significance, 1) + " standard errors)";
}

// How close a term comes to counting: 1 where it meets the nearer of its two limits.
double closeness(const ResidualSurfaceTerm& t, const AffineEstimationOptions& o) {
  return std::min(t.significance / o.insufficiency_significance, t.swing / o.insufficiency_threshold);
}

// Words for the user about the residual surface: what was measured and against what.
std::string diagnose(const AffineEstimate& e, const AffineEstimationOptions& o) {
  const std::string limits = fixed(o.insufficiency_threshold, 2) + " px and " +
                             fixed(o.insufficiency_significance, 1) + " standard errors";
  std::string text;
  if (e.sufficient) {
    const ResidualSurfaceTerm* closest = nullptr;
    for (const ResidualSurfaceTerm& t : e.position_terms) {
      if (closest == nullptr || closeness(t, o) > closeness(*closest, o)) closest = &t;
    }
    text = "affine correction is sufficient: no position-dependent term of the vertical residual after the fit"
           " reaches both " + limits;
    if (closest != nullptr) text += " (the closest: " + termText(*closest) + ")";
    if (e.surface_cells <= 6) {
      text += "; but the matches lie in only " + std::to_string(e.surface_cells) +
              " of the 64 cells of the image, too few to judge pitch / yaw: give pairs with texture all over";
    }
    return text;
  }
  const ResidualSurfaceTerm* largest = nullptr;
  std::string counted;
  for (const ResidualSurfaceTerm& t : e.position_terms) {
    if (!t.counts) continue;
    if (largest == nullptr || t.swing > largest->swing) largest = &t;
    counted += (counted.empty() ? "" : ", ") + termText(t);
  }
  text = "affine correction is NOT sufficient: after the affine fit the vertical residual still changes across the"
         " image by " + counted + ", each at least " + limits;
  // By the surface coefficient (surfaceTerms): 2 y, 3 x^2, 4 x*y, 5 y^2.
  if (largest->index == 2) {
    text += "; mostly growing with y as a focal-length difference does: try fitting the scale (--fit-scale);"
            " if that does not help,";
  } else if (largest->index == 4) {
    text += "; mostly growing towards the corners (x*y) as a relative yaw of the cameras does;";
  } else if (largest->index == 5) {
    text += "; mostly growing towards the top and bottom (y^2) as a relative pitch of the cameras does;";
  } else {
    text += "; mostly growing towards the left and right (x^2) as a lens difference does;";
  }
  text += " the rig has pitch / yaw (or lens) differences that a roll and shift cannot remove."
          " Use the rectify nodelet's `calibrated` mode with a full stereo calibration"
          " (ROS camera_calibration's cameracalibrator.py, or cv::stereoCalibrate) instead.";
  return text;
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

  if (!fitResidualSurface(matches, inliers, model, centre, size, options.ransac_threshold, &e)) {
    return Status::Error("affine estimation: too few inliers to check the residual for position dependence" + advice);
  }
  e.position_dependence = surfaceSpread(e.residual_surface);
  e.position_terms = positionTerms(e, options);
  e.sufficient = std::none_of(e.position_terms.begin(), e.position_terms.end(),
                              [](const ResidualSurfaceTerm& t) { return t.counts; });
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
