// Checks of one confidence_filter output (disparity + confidence, CV_32FC1 views of the
// messages) for confidence_fill_test_node: consistency of the confidence with the disparity,
// measured pixels against the invalidate output of the same frame, the filled pixels against
// the rule of the fill mode (recomputed here, independently of the core, from the invalidate
// output's measured pixels) and against the scene's ground truth. Each returns counts; the
// thresholds are the test's business. ROS-free.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <opencv2/core.hpp>
#include <sstream>
#include <string>

#include "embedded_stereo/core/confidence/confidence_levels.h"
#include "embedded_stereo/core/confidence_options.h"

namespace embedded_stereo {
namespace testing_support {

// Confidence against disparity of one output frame.
struct ConfidenceFigures {
  int pixels = 0;              // pixels in the image
  int finite = 0;              // pixels with a disparity
  int measured = 0;            // finite, confidence >= kMinMeasuredConfidence
  int filled = 0;              // confidence exactly kFilledConfidence
  int out_of_range = 0;        // confidence NaN or outside [0, 1]
  int zero_mismatch = 0;       // confidence == 0 exactly where the disparity is not NaN, or not
                               // 0 where it is NaN
  int odd_low_confidence = 0;  // confidence in (0, kMinMeasuredConfidence), not kFilledConfidence
  double density() const { return pixels ? double(finite) / pixels : 0.0; }
};

inline ConfidenceFigures checkConfidence(const cv::Mat& disparity, const cv::Mat& confidence) {
  ConfidenceFigures f;
  for (int y = 0; y < disparity.rows; ++y) {
    for (int x = 0; x < disparity.cols; ++x) {
      const float d = disparity.at<float>(y, x), c = confidence.at<float>(y, x);
      const bool valid = std::isfinite(d);
      ++f.pixels;
      f.finite += valid;
      f.out_of_range += !(c >= 0.0f && c <= 1.0f);
      f.zero_mismatch += valid != (c != kInvalidConfidence);
      f.measured += valid && c >= kMinMeasuredConfidence;
      f.filled += c == kFilledConfidence;
      f.odd_low_confidence += c > 0.0f && c < kMinMeasuredConfidence && c != kFilledConfidence;
    }
  }
  return f;
}

// Bit-exact equality of two floats (NaN equal to NaN of the same bits).
inline bool sameBits(float a, float b) { return std::memcmp(&a, &b, sizeof(float)) == 0; }

// The measured pixels of a fill output against the invalidate output of the same frame
// (reference: its finite pixels are exactly the measured ones).
struct MeasuredFigures {
  int reference_measured = 0;  // finite pixels of the reference
  int lost = 0;                // measured in the reference, not measured here
  int gained = 0;              // measured here, invalid in the reference
  int changed = 0;             // measured in both, disparity or confidence not bit-identical
};

inline MeasuredFigures compareMeasured(const cv::Mat& disparity, const cv::Mat& confidence,
                                       const cv::Mat& ref_disparity,
                                       const cv::Mat& ref_confidence) {
  MeasuredFigures f;
  for (int y = 0; y < disparity.rows; ++y) {
    for (int x = 0; x < disparity.cols; ++x) {
      const bool ref = std::isfinite(ref_disparity.at<float>(y, x));
      const bool here = std::isfinite(disparity.at<float>(y, x)) &&
                        confidence.at<float>(y, x) >= kMinMeasuredConfidence;
      f.reference_measured += ref;
      f.lost += ref && !here;
      f.gained += here && !ref;
      f.changed += ref && here &&
                   !(sameBits(disparity.at<float>(y, x), ref_disparity.at<float>(y, x)) &&
                     sameBits(confidence.at<float>(y, x), ref_confidence.at<float>(y, x)));
    }
  }
  return f;
}

// What the fill rule gives at one unmeasured pixel: no value, or a value (nearest: any of the
// values of the measured pixels at the smallest Euclidean distance, lo..hi).
struct ExpectedFill {
  bool has = false;
  float lo = 0.0f, hi = 0.0f;
};

// The fill rule of FillStrategy (core confidence_options.h), evaluated at (x, y) from the
// measured (finite) pixels of `ref`; brute force, O(window) or O(distance^2) per pixel.
inline ExpectedFill expectedFill(FillStrategy strategy, int window_size, const cv::Mat& ref,
                                 int x, int y) {
  ExpectedFill e;
  auto measured = [&](int u, int v) { return std::isfinite(ref.at<float>(v, u)); };
  const int cols = ref.cols, rows = ref.rows;
  auto set = [&](float value) { e.has = true, e.lo = e.hi = value; };
  switch (strategy) {
    case FillStrategy::kInvalidate: break;
    case FillStrategy::kPrevious: {  // previous measured on the row, else the row's first
      for (int u = x - 1; u >= 0 && !e.has; --u)
        if (measured(u, y)) set(ref.at<float>(y, u));
      for (int u = x + 1; u < cols && !e.has; ++u)
        if (measured(u, y)) set(ref.at<float>(y, u));
      break;
    }
    case FillStrategy::kBackground: {  // min of the gap's bounds on the row, else the one
      int l = x - 1, r = x + 1;
      while (l >= 0 && !measured(l, y)) --l;
      while (r < cols && !measured(r, y)) ++r;
      if (l >= 0 && r < cols) set(std::min(ref.at<float>(y, l), ref.at<float>(y, r)));
      else if (l >= 0) set(ref.at<float>(y, l));
      else if (r < cols) set(ref.at<float>(y, r));
      break;
    }
    case FillStrategy::kNearestDiagonal: {  // fewest diagonal steps; tie: smaller disparity
      for (int k = 1; !e.has && k < std::max(cols, rows); ++k) {
        float best = std::numeric_limits<float>::infinity();
        for (int dy : {-1, 1})
          for (int dx : {-1, 1}) {
            const int u = x + dx * k, v = y + dy * k;
            if (u >= 0 && u < cols && v >= 0 && v < rows && measured(u, v))
              best = std::min(best, ref.at<float>(v, u));
          }
        if (std::isfinite(best)) set(best);
      }
      break;
    }
    case FillStrategy::kWeighted: {  // Gaussian normalised convolution, sigma = max(0.5, r/2)
      const int radius = window_size / 2;
      const double sigma = std::max(0.5, radius / 2.0);
      double sum = 0, weight = 0;
      for (int v = std::max(0, y - radius); v <= std::min(rows - 1, y + radius); ++v)
        for (int u = std::max(0, x - radius); u <= std::min(cols - 1, x + radius); ++u) {
          if (!measured(u, v)) continue;
          const double w = std::exp(-((u - x) * (u - x) + (v - y) * (v - y)) / (2 * sigma * sigma));
          sum += w * ref.at<float>(v, u);
          weight += w;
        }
      if (weight > 0) set(static_cast<float>(sum / weight));
      break;
    }
    case FillStrategy::kNearest: {  // rings of growing Chebyshev radius until none can be nearer
      long best_d2 = std::numeric_limits<long>::max();
      for (int r = 1; r < std::max(cols, rows) && long(r) * r <= best_d2; ++r) {
        for (int v = y - r; v <= y + r; ++v) {
          if (v < 0 || v >= rows) continue;
          const int step = (v == y - r || v == y + r) ? 1 : 2 * r;
          for (int u = x - r; u <= x + r; u += step) {
            if (u < 0 || u >= cols || !measured(u, v)) continue;
            const long d2 = long(u - x) * (u - x) + long(v - y) * (v - y);
            const float value = ref.at<float>(v, u);
            if (d2 < best_d2) best_d2 = d2, e.has = true, e.lo = e.hi = value;
            else if (d2 == best_d2) e.lo = std::min(e.lo, value), e.hi = std::max(e.hi, value);
          }
        }
      }
      break;
    }
  }
  return e;
}

// A fill output against its rule at every pixel the reference leaves unmeasured.
struct RuleFigures {
  int unmeasured = 0;     // pixels without a disparity in the reference
  int wrong_set = 0;      // filled (confidence kFilledConfidence) != the rule finds a value
  int wrong_value = 0;    // filled, but the value is not the rule's (tolerance below)
  std::string first;      // the first violation, for the message
};

inline RuleFigures checkFillRule(FillStrategy strategy, int window_size, const cv::Mat& ref,
                                 const cv::Mat& disparity, const cv::Mat& confidence) {
  RuleFigures f;
  for (int y = 0; y < ref.rows; ++y) {
    for (int x = 0; x < ref.cols; ++x) {
      if (std::isfinite(ref.at<float>(y, x))) continue;
      ++f.unmeasured;
      const ExpectedFill e = expectedFill(strategy, window_size, ref, x, y);
      const bool filled = confidence.at<float>(y, x) == kFilledConfidence;
      const float d = disparity.at<float>(y, x);
      // Copies are exact; the weighted mean is float here and in the core: 1e-3 px.
      const float tol = strategy == FillStrategy::kWeighted ? 1e-3f : 1e-5f;
      std::ostringstream why;
      if (filled != e.has) {
        ++f.wrong_set;
        why << "(" << x << "," << y << ") " << (filled ? "filled" : "not filled")
            << ", the rule " << (e.has ? "finds a value" : "finds none");
      } else if (filled && !(d >= e.lo - tol && d <= e.hi + tol)) {
        ++f.wrong_value;
        why << "(" << x << "," << y << ") filled with " << d << ", the rule gives " << e.lo
            << (e.hi != e.lo ? ".." + std::to_string(e.hi) : std::string());
      }
      if (f.first.empty()) f.first = why.str();
    }
  }
  return f;
}

// The pixels of `ref` without a disparity that have measured (finite) pixels on both sides in
// their row: the gaps a scanline fill can bound, as opposed to those open to the border.
// CV_8U, 255 = such a pixel.
inline cv::Mat boundedRowGaps(const cv::Mat& ref) {
  cv::Mat gaps(ref.size(), CV_8U, cv::Scalar(0));
  for (int y = 0; y < ref.rows; ++y) {
    int first = -1, last = -1;
    for (int x = 0; x < ref.cols; ++x)
      if (std::isfinite(ref.at<float>(y, x))) last = x, first = first < 0 ? x : first;
    for (int x = first + 1; first >= 0 && x < last; ++x)
      if (!std::isfinite(ref.at<float>(y, x))) gaps.at<uchar>(y, x) = 255;
  }
  return gaps;
}

// Filled pixels against the ground-truth disparity (CV_32F, NaN where unknown), in `region`
// (CV_8U, != 0 = counted; empty = everywhere).
struct FilledTruthFigures {
  int filled = 0;            // filled pixels with a known true disparity
  int within_one_pixel = 0;  // of those, |d - d_true| <= 1
  double mean_abs_error = 0;  // pixels
  double withinOne() const { return filled ? double(within_one_pixel) / filled : 0.0; }
};

inline FilledTruthFigures checkFilledAgainstTruth(const cv::Mat& disparity,
                                                  const cv::Mat& confidence,
                                                  const cv::Mat& true_disparity,
                                                  const cv::Mat& region = cv::Mat()) {
  FilledTruthFigures f;
  double sum = 0;
  for (int y = 0; y < disparity.rows; ++y) {
    for (int x = 0; x < disparity.cols; ++x) {
      const float t = true_disparity.at<float>(y, x);
      if (confidence.at<float>(y, x) != kFilledConfidence || !std::isfinite(t)) continue;
      if (!region.empty() && !region.at<uchar>(y, x)) continue;
      const double err = std::abs(disparity.at<float>(y, x) - t);
      ++f.filled;
      f.within_one_pixel += err <= 1.0;
      sum += err;
    }
  }
  f.mean_abs_error = f.filled ? sum / f.filled : NAN;
  return f;
}

}  // namespace testing_support
}  // namespace embedded_stereo
