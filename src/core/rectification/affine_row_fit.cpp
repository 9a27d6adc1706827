// Robust fit of the row model (see affine_row_fit.h).
#include "affine_row_fit.h"

#include <algorithm>
#include <cmath>
#include <random>

#include <Eigen/Dense>

namespace embedded_stereo {
namespace affine_internal {
namespace {

constexpr double kMaxRoll = 15.0 * 3.14159265358979323846 / 180.0;  // as checkAffineCorrection
constexpr double kMinScale = 0.8, kMaxScale = 1.25;
constexpr double kMinSampleSpread = 20.0;  // pixels between the matches of a minimal sample
constexpr int kMaxIterations = 30;

bool plausible(const RowModel& m) {
  return std::isfinite(m.roll) && std::isfinite(m.scale) && std::isfinite(m.ty) &&
         std::abs(m.roll) <= kMaxRoll && m.scale >= kMinScale && m.scale <= kMaxScale;
}

// Least squares over matches[indices]; see the header for the method.
bool fitIndexed(const std::vector<FeatureMatch>& matches, const std::vector<int>& indices,
                const cv::Point2d& centre, bool fit_scale, RowModel* model) {
  const int n = static_cast<int>(indices.size());
  const int unknowns = fit_scale ? 3 : 2;
  if (n < unknowns) return false;
  // Linear start, in units of 1000 pixels for u and v (better conditioned normal equations).
  constexpr double kUnit = 1000.0;
  Eigen::Matrix3d ata = Eigen::Matrix3d::Zero();
  Eigen::Vector3d atb = Eigen::Vector3d::Zero();
  for (const int i : indices) {
    const FeatureMatch& m = matches[i];
    const double u = (m.right.x - centre.x) / kUnit, v = (m.right.y - centre.y) / kUnit;
    const double target = m.left.y - centre.y - (fit_scale ? 0.0 : v * kUnit);
    const Eigen::Vector3d row = fit_scale ? Eigen::Vector3d(u, v, 1.0) : Eigen::Vector3d(u, 1.0, 0.0);
    ata += row * row.transpose();
    atb += row * target;
  }
  RowModel start;
  if (fit_scale) {
    const Eigen::Matrix3d& a = ata;
    if (!(std::abs(a.determinant()) > 1e-12 * std::pow(a.trace(), 3))) return false;
    const Eigen::Vector3d x = a.ldlt().solve(atb);
    const double sa = x(0) / kUnit, sb = x(1) / kUnit;
    start.roll = std::atan2(sa, sb);
    start.scale = std::hypot(sa, sb);
    start.ty = x(2);
  } else {
    const Eigen::Matrix2d a = ata.topLeftCorner<2, 2>();
    if (!(std::abs(a.determinant()) > 1e-12 * a.trace() * a.trace())) return false;
    const Eigen::Vector2d x = a.ldlt().solve(atb.head<2>());
    start.roll = std::asin(std::max(-0.5, std::min(0.5, x(0) / kUnit)));
    start.ty = x(1);
  }
  if (!plausible(start)) return false;

  // Gauss-Newton on (roll, [scale], ty): y' = s (sin u + cos v) + cy + ty.
  RowModel m = start;
  for (int iteration = 0; iteration < kMaxIterations; ++iteration) {
    const double sn = std::sin(m.roll), cs = std::cos(m.roll);
    Eigen::Matrix3d jtj = Eigen::Matrix3d::Zero();
    Eigen::Vector3d jtr = Eigen::Vector3d::Zero();
    for (const int i : indices) {
      const FeatureMatch& f = matches[i];
      const double u = f.right.x - centre.x, v = f.right.y - centre.y;
      const double r = f.left.y - (m.scale * (sn * u + cs * v) + centre.y + m.ty);
      const double d_roll = m.scale * (cs * u - sn * v) / kUnit;  // per milliradian-ish unit
      const double d_scale = (sn * u + cs * v) / kUnit;
      const Eigen::Vector3d j = fit_scale ? Eigen::Vector3d(d_roll, d_scale, 1.0)
                                          : Eigen::Vector3d(d_roll, 1.0, 0.0);
      jtj += j * j.transpose();
      jtr += j * r;
    }
    Eigen::Vector3d step = Eigen::Vector3d::Zero();
    if (fit_scale) {
      step = jtj.ldlt().solve(jtr);
    } else {
      step.head<2>() = jtj.topLeftCorner<2, 2>().ldlt().solve(jtr.head<2>());
    }
    if (!step.allFinite()) return false;
    m.roll += step(0) / kUnit;
    if (fit_scale) {
      m.scale += step(1) / kUnit;
      m.ty += step(2);
    } else {
      m.ty += step(1);
    }
    if (!plausible(m)) return false;
    if (std::abs(step(0) / kUnit) < 1e-13 && std::abs(fit_scale ? step(2) : step(1)) < 1e-10) break;
  }
  *model = m;
  return true;
}

}  // namespace

double rowResidual(const RowModel& model, const cv::Point2d& centre, const FeatureMatch& match) {
  const double u = match.right.x - centre.x, v = match.right.y - centre.y;
  return match.left.y -
         (model.scale * (std::sin(model.roll) * u + std::cos(model.roll) * v) + centre.y + model.ty);
}

bool fitRows(const std::vector<FeatureMatch>& matches, const std::vector<char>& use,
             const cv::Point2d& centre, bool fit_scale, RowModel* model) {
  std::vector<int> indices;
  for (size_t i = 0; i < matches.size() && i < use.size(); ++i) {
    if (use[i]) indices.push_back(static_cast<int>(i));
  }
  return fitIndexed(matches, indices, centre, fit_scale, model);
}

bool robustRowFit(const std::vector<FeatureMatch>& matches, const cv::Point2d& centre,
                  bool fit_scale, double threshold, int iterations, uint64_t seed,
                  int min_inliers, RowModel* model, std::vector<char>* inliers) {
  const int n = static_cast<int>(matches.size());
  const int sample_size = fit_scale ? 3 : 2;
  if (n < sample_size) return false;
  const double t2 = threshold * threshold;
  std::mt19937_64 random(seed);
  std::uniform_int_distribution<int> pick(0, n - 1);

  // Residuals of all matches under a model, computed with sin / cos once.
  std::vector<double> u(n), v(n);
  for (int i = 0; i < n; ++i) {
    u[i] = matches[i].right.x - centre.x;
    v[i] = matches[i].right.y - centre.y;
  }
  const auto cost = [&](const RowModel& m) {
    const double a = m.scale * std::sin(m.roll), b = m.scale * std::cos(m.roll);
    double total = 0;
    for (int i = 0; i < n; ++i) {
      const double r = matches[i].left.y - (a * u[i] + b * v[i] + centre.y + m.ty);
      total += std::min(r * r, t2);
    }
    return total;
  };

  bool found = false;
  RowModel best;
  double best_cost = 0;
  std::vector<int> sample(sample_size);
  for (int iteration = 0; iteration < iterations; ++iteration) {
    for (int& s : sample) s = pick(random);
    double min_u = u[sample[0]], max_u = min_u, min_v = v[sample[0]], max_v = min_v;
    for (const int s : sample) {
      min_u = std::min(min_u, u[s]);
      max_u = std::max(max_u, u[s]);
      min_v = std::min(min_v, v[s]);
      max_v = std::max(max_v, v[s]);
    }
    if (max_u - min_u < kMinSampleSpread) continue;
    if (fit_scale && max_v - min_v < kMinSampleSpread) continue;
    RowModel candidate;
    if (!fitIndexed(matches, sample, centre, fit_scale, &candidate)) continue;
    const double c = cost(candidate);
    if (!found || c < best_cost) {
      found = true;
      best = candidate;
      best_cost = c;
    }
  }
  if (!found) return false;

  // Refit on the inliers and re-select, twice.
  std::vector<char> in(n, 0);
  for (int round = 0; round < 3; ++round) {
    int count = 0;
    for (int i = 0; i < n; ++i) {
      in[i] = std::abs(rowResidual(best, centre, matches[i])) < threshold;
      count += in[i];
    }
    if (count < min_inliers) return false;
    if (round == 2) break;
    RowModel refit;
    if (!fitRows(matches, in, centre, fit_scale, &refit)) return false;
    best = refit;
  }
  *model = best;
  *inliers = in;
  return true;
}

}  // namespace affine_internal
}  // namespace embedded_stereo
