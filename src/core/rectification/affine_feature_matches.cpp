// Feature correspondences for the affine self-calibration (see affine_feature_matches.h).
#include "affine_feature_matches.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include <opencv2/core/hal/hal.hpp>
#include <opencv2/features2d.hpp>
#include <opencv2/imgproc.hpp>

namespace embedded_stereo {
namespace affine_internal {
namespace {

constexpr double kMaxVerticalFraction = 0.10;  // of the height: |y_left - y_right|
constexpr double kNegativeSlackFraction = 0.03;  // of the width: x_left - x_right >= -slack

cv::Ptr<cv::Feature2D> makeDetector(const AffineEstimationOptions& options) {
  if (options.features == "akaze") {
    // A lower threshold than the default 0.001 so that calm scenes still give features;
    // the strongest max_features are kept afterwards.
    return cv::AKAZE::create(cv::AKAZE::DESCRIPTOR_MLDB, 0, 3, 0.0005f);
  }
  return cv::ORB::create(options.max_features, 1.2f, 8, 31, 0, 2, cv::ORB::HARRIS_SCORE, 31, 10);
}

Status detect(const cv::Ptr<cv::Feature2D>& detector, const cv::Mat& grey, int max_features,
              std::vector<cv::KeyPoint>* keypoints, cv::Mat* descriptors) {
  try {
    detector->detect(grey, *keypoints);
    cv::KeyPointsFilter::retainBest(*keypoints, max_features);
    detector->compute(grey, *keypoints, *descriptors);
  } catch (const cv::Exception& e) {
    return Status::Error(std::string("affine estimation: feature detection failed: ") + e.what());
  }
  return Status::Ok();
}

// Bilinear reference disparity at a left position, NaN unless all four neighbours are known.
double referenceAt(const cv::Mat& reference, const cv::Point2d& p) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  if (reference.empty()) return nan;
  const int x0 = static_cast<int>(std::floor(p.x)), y0 = static_cast<int>(std::floor(p.y));
  if (x0 < 0 || y0 < 0 || x0 + 1 >= reference.cols || y0 + 1 >= reference.rows) return nan;
  const float d00 = reference.at<float>(y0, x0), d01 = reference.at<float>(y0, x0 + 1);
  const float d10 = reference.at<float>(y0 + 1, x0), d11 = reference.at<float>(y0 + 1, x0 + 1);
  for (const float d : {d00, d01, d10, d11}) {
    if (!(d > 0.0f) || !std::isfinite(d)) return nan;
  }
  const double fx = p.x - x0, fy = p.y - y0;
  return (1 - fy) * ((1 - fx) * d00 + fx * d01) + fy * ((1 - fx) * d10 + fx * d11);
}

// Refines `right` (the match of the left point `left`) to a fraction of a pixel: Lucas-Kanade
// translation of a kPatch x kPatch window (Gauss-Newton on the sum of squared differences,
// the right view sampled bilinearly). False when the window is too close to the border, has
// no texture in both directions, does not converge, moves too far, or does not look alike.
constexpr int kPatch = 15;
constexpr int kPatchMargin = kPatch / 2 + 3;
constexpr int kRefineIterations = 15;
constexpr double kMaxRefinement = 3.0;     // pixels
constexpr double kMinEigenvalue = 4.0;     // mean squared gradient, grey levels per pixel
constexpr double kMinCorrelation = 0.8;    // normalized cross-correlation of the windows

struct RightGradients {
  cv::Mat grey, dx, dy;  // CV_32F
};

bool inside(const cv::Point2d& p, const cv::Size& size) {
  return p.x >= kPatchMargin && p.y >= kPatchMargin && p.x < size.width - kPatchMargin &&
         p.y < size.height - kPatchMargin;
}

bool refineMatch(const cv::Mat& left_grey, const RightGradients& right, const cv::Point2d& left,
                 cv::Point2d* match) {
  const cv::Size size = left_grey.size(), window(kPatch, kPatch);
  if (!inside(left, size) || !inside(*match, size)) return false;
  cv::Mat templ, patch, gx, gy;
  cv::getRectSubPix(left_grey, window, left, templ, CV_32F);
  cv::Point2d p = *match;
  bool converged = false;
  for (int iteration = 0; iteration < kRefineIterations && !converged; ++iteration) {
    cv::getRectSubPix(right.grey, window, p, patch, CV_32F);
    cv::getRectSubPix(right.dx, window, p, gx, CV_32F);
    cv::getRectSubPix(right.dy, window, p, gy, CV_32F);
    double a = 0, b = 0, c = 0, ex = 0, ey = 0;
    for (int j = 0; j < kPatch; ++j) {
      const float* t = templ.ptr<float>(j);
      const float* q = patch.ptr<float>(j);
      const float* u = gx.ptr<float>(j);
      const float* v = gy.ptr<float>(j);
      for (int i = 0; i < kPatch; ++i) {
        const double e = t[i] - q[i];
        a += u[i] * u[i];
        b += u[i] * v[i];
        c += v[i] * v[i];
        ex += u[i] * e;
        ey += v[i] * e;
      }
    }
    const double n = kPatch * kPatch;
    const double smallest = 0.5 * (a + c - std::sqrt((a - c) * (a - c) + 4 * b * b)) / n;
    if (!(smallest > kMinEigenvalue)) return false;
    const double det = a * c - b * b;
    const double step_x = (c * ex - b * ey) / det, step_y = (a * ey - b * ex) / det;
    p.x += step_x;
    p.y += step_y;
    if (std::hypot(p.x - match->x, p.y - match->y) > kMaxRefinement || !inside(p, size)) return false;
    converged = std::hypot(step_x, step_y) < 0.005;
  }
  if (!converged) return false;
  cv::getRectSubPix(right.grey, window, p, patch, CV_32F);
  cv::Mat correlation;
  cv::matchTemplate(patch, templ, correlation, cv::TM_CCOEFF_NORMED);
  if (!(correlation.at<float>(0, 0) >= kMinCorrelation)) return false;
  *match = p;
  return true;
}

// The plausibility gate of a match (pixels).
struct Gate {
  double max_dy;         // |y_left - y_right|
  double slack;          // x_left - x_right >= -slack
  double max_disparity;  // x_left - x_right <= max_disparity
};

struct GatedMatch {
  int left, right;
  int distance, second_distance;  // Hamming; second best of the left feature, -1 if none
};

// Brute-force Hamming matching restricted to pairs inside the gate, mutual best (the left
// feature's best right candidate has that left feature as its best), with the left feature's
// second-best distance for the ratio test. The right features are sorted by row so that only
// the rows of the gate are visited.
std::vector<GatedMatch> gatedMatches(const std::vector<cv::KeyPoint>& left, const cv::Mat& left_descriptors,
                                     const std::vector<cv::KeyPoint>& right, const cv::Mat& right_descriptors,
                                     const Gate& gate) {
  const int bytes = left_descriptors.cols;
  std::vector<int> by_row(right.size());
  for (size_t j = 0; j < right.size(); ++j) by_row[j] = static_cast<int>(j);
  std::sort(by_row.begin(), by_row.end(), [&](int a, int b) { return right[a].pt.y < right[b].pt.y; });
  std::vector<float> rows(by_row.size());
  for (size_t k = 0; k < by_row.size(); ++k) rows[k] = right[by_row[k]].pt.y;

  constexpr int kNone = std::numeric_limits<int>::max();
  std::vector<GatedMatch> best_of_left(left.size(), GatedMatch{-1, -1, kNone, kNone});
  std::vector<int> best_of_right(right.size(), -1), best_right_distance(right.size(), kNone);
  for (size_t i = 0; i < left.size(); ++i) {
    const cv::Point2f& p = left[i].pt;
    const auto first = std::lower_bound(rows.begin(), rows.end(), static_cast<float>(p.y - gate.max_dy));
    const uchar* a = left_descriptors.ptr<uchar>(static_cast<int>(i));
    GatedMatch& best = best_of_left[i];
    best.left = static_cast<int>(i);
    for (auto it = first; it != rows.end() && *it <= p.y + gate.max_dy; ++it) {
      const int j = by_row[it - rows.begin()];
      const double disparity = p.x - right[j].pt.x;
      if (disparity < -gate.slack || disparity > gate.max_disparity) continue;
      const int d = cv::hal::normHamming(a, right_descriptors.ptr<uchar>(j), bytes);
      if (d < best.distance) {
        best.second_distance = best.distance;
        best.distance = d;
        best.right = j;
      } else if (d < best.second_distance) {
        best.second_distance = d;
      }
      if (d < best_right_distance[j]) {
        best_right_distance[j] = d;
        best_of_right[j] = static_cast<int>(i);
      }
    }
  }
  std::vector<GatedMatch> mutual;
  for (GatedMatch& m : best_of_left) {
    if (m.right < 0 || best_of_right[m.right] != m.left) continue;
    if (m.second_distance == kNone) m.second_distance = -1;
    mutual.push_back(m);
  }
  return mutual;
}

}  // namespace

Status greyForFeatures(const cv::Mat& image, const char* what, cv::Mat* grey) {
  switch (image.type()) {
    case CV_8UC1: *grey = image; break;
    case CV_8UC3: cv::cvtColor(image, *grey, cv::COLOR_BGR2GRAY); break;
    case CV_8UC4: cv::cvtColor(image, *grey, cv::COLOR_BGRA2GRAY); break;
    case CV_16UC1: image.convertTo(*grey, CV_8U, 1.0 / 256.0); break;
    default:
      return Status::Error(std::string("affine estimation: the ") + what + " image has type " +
                           cv::typeToString(image.type()) + " (mono8, bgr8, bgra8 or mono16 expected)");
  }
  return Status::Ok();
}

Status matchPair(const cv::Mat& left_grey, const cv::Mat& right_grey, const cv::Mat& reference,
                 const AffineEstimationOptions& options, std::vector<FeatureMatch>* matches,
                 int* found) {
  const cv::Ptr<cv::Feature2D> detector = makeDetector(options);
  std::vector<cv::KeyPoint> left_points, right_points;
  cv::Mat left_descriptors, right_descriptors;
  Status s = detect(detector, left_grey, options.max_features, &left_points, &left_descriptors);
  if (!s.ok()) return s;
  s = detect(detector, right_grey, options.max_features, &right_points, &right_descriptors);
  if (!s.ok()) return s;
  *found = 0;
  if (left_points.size() < 2 || right_points.size() < 2) return Status::Ok();

  if (left_descriptors.type() != CV_8U || right_descriptors.type() != CV_8U ||
      left_descriptors.cols != right_descriptors.cols) {
    return Status::Error("affine estimation: the features' descriptors are not binary");
  }

  RightGradients gradients;
  right_grey.convertTo(gradients.grey, CV_32F);
  cv::Sobel(gradients.grey, gradients.dx, CV_32F, 1, 0, 3, 1.0 / 8.0);
  cv::Sobel(gradients.grey, gradients.dy, CV_32F, 0, 1, 3, 1.0 / 8.0);
  const Gate gate{kMaxVerticalFraction * left_grey.rows, kNegativeSlackFraction * left_grey.cols,
                  options.max_disparity > 0 ? options.max_disparity : left_grey.cols / 4.0};
  const std::vector<GatedMatch> gated =
      gatedMatches(left_points, left_descriptors, right_points, right_descriptors, gate);
  for (const GatedMatch& m : gated) {
    // Lowe's ratio test among the plausible candidates of the left feature.
    if (options.match_ratio > 0 && m.second_distance >= 0 &&
        m.distance >= options.match_ratio * m.second_distance) {
      continue;
    }
    ++*found;
    const cv::Point2d l(left_points[m.left].pt);
    cv::Point2d r(right_points[m.right].pt);
    if (!refineMatch(left_grey, gradients, l, &r)) continue;
    matches->push_back({l, r, referenceAt(reference, l)});
  }
  return Status::Ok();
}

}  // namespace affine_internal
}  // namespace embedded_stereo
