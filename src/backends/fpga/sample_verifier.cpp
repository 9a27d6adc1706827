#include "sample_verifier.h"

#include <algorithm>
#include <cstdint>
#include <cstdio>

#include "embedded_stereo/core/confidence/confidence_checks.h"
#include "embedded_stereo/core/disparity.h"
#include "embedded_stereo/core/row_dispatch.h"
#include "embedded_stereo/core/subpixel.h"

namespace embedded_stereo {
namespace fpga {
namespace {

// The two cost curves of a sampled pixel from its patches (`window` rows of `columns`
// prefiltered values each, lp from column x - r + lo_shift, rp from x - r - hi_shift), in one
// loop nest whose innermost loop runs over the disparities (16-bit: a window of at most
// 11 x 11 sums to at most 30855):
//  - left view, reversed: left_reversed[D-1-k] = cost(x, d) = sum |L'(x+i) - R'(x+i-d)|, R'(x+i-d)
//    at rp index i + r + hi_shift - dmax + (D-1-k);
//  - right view at column x: right[k] = cost(x + d, d) = sum |L'(x+d+i) - R'(x+i)|, L'(x+d+i) at
//    lp index i + r - lo_shift + dmin + k.
// Disparities a pass of costCurves() keeps in registers (one 256-bit vector of 16-bit sums).
constexpr int kCurveLanes = 16;

EMBEDDED_STEREO_ROW_CLONES
void costCurves(const uint16_t* __restrict lp, const uint16_t* __restrict rp, int stride, int window, int lo_shift,
                int hi_shift, int dmin, int D, uint16_t* __restrict left_reversed, uint16_t* __restrict right) {
  const int r = window / 2, dmax = dmin + D - 1;
  for (int k0 = 0; k0 < D; k0 += kCurveLanes) {
    uint16_t sum_left[kCurveLanes] = {}, sum_right[kCurveLanes] = {};
    for (int j = 0; j < window; ++j) {
      const uint16_t* lrow = lp + static_cast<size_t>(j) * stride;
      const uint16_t* rrow = rp + static_cast<size_t>(j) * stride;
      for (int i = -r; i <= r; ++i) {
        const int l = lrow[i + r - lo_shift], v = rrow[i + r + hi_shift];
        const uint16_t* rs = rrow + (i + r + hi_shift - dmax + k0);
        const uint16_t* ls = lrow + (i + r - lo_shift + dmin + k0);
        for (int t = 0; t < kCurveLanes; ++t) {
          const int a = rs[t], b = ls[t];
          sum_left[t] = static_cast<uint16_t>(sum_left[t] + (l > a ? l - a : a - l));
          sum_right[t] = static_cast<uint16_t>(sum_right[t] + (b > v ? b - v : v - b));
        }
      }
    }
    for (int t = 0; t < kCurveLanes; ++t) {
      left_reversed[k0 + t] = sum_left[t];
      right[k0 + t] = sum_right[t];
    }
  }
}

int pixelAt(const cv::Mat& grey, int x, int y) {
  x = std::min(std::max(x, 0), grey.cols - 1);
  y = std::min(std::max(y, 0), grey.rows - 1);
  return grey.ptr<uint8_t>(y)[x];
}

// The prefiltered value at (x, y), borders replicated (applyPrefilter()'s rule).
int filteredAt(const cv::Mat& grey, const MatcherOptions& o, int x, int y) {
  if (o.prefilter != Prefilter::kSobelX) return pixelAt(grey, x, y);
  const int g = (pixelAt(grey, x + 1, y - 1) - pixelAt(grey, x - 1, y - 1)) +
                2 * (pixelAt(grey, x + 1, y) - pixelAt(grey, x - 1, y)) +
                (pixelAt(grey, x + 1, y + 1) - pixelAt(grey, x - 1, y + 1));
  return std::min(std::max(g, -o.prefilter_cap), o.prefilter_cap) + o.prefilter_cap;
}

// The sample's positions: pixels whose window lies inside a width x height image, drawn from
// `seed` by a tiny deterministic generator (xorshift32).
class SamplePositions {
 public:
  // Rows [first_row, end_row) only (clamped to those whose window lies inside the image).
  SamplePositions(uint32_t seed, int width, int height, int r, int first_row = 0, int end_row = INT32_MAX)
      : state_(seed * 2654435761u + 0x9E3779B9u), width_(width), r_(r),
        first_row_(std::max(first_row, r)), rows_(std::min(end_row, height - r) - first_row_) {
    if (state_ == 0) state_ = 1;
  }
  bool empty() const { return rows_ < 1; }
  void next(int* x, int* y) {
    *x = r_ + static_cast<int>(random() % static_cast<uint32_t>(width_ - 2 * r_));
    *y = first_row_ + static_cast<int>(random() % static_cast<uint32_t>(rows_));
  }

 private:
  uint32_t random() {
    state_ ^= state_ << 13;
    state_ ^= state_ >> 17;
    state_ ^= state_ << 5;
    return state_;
  }
  uint32_t state_;
  int width_, r_, first_row_, rows_;
};

}  // namespace

void SampleVerifier::fillPatch(const cv::Mat& grey, const MatcherOptions& o, int y, int first, int columns,
                               std::vector<uint16_t>* patch) {
  const int window = o.window_size, r = window / 2, W = grey.cols, H = grey.rows;
  const bool sobel = o.prefilter == Prefilter::kSobelX;
  const int cap = o.prefilter_cap;
  const int stride = columns + kCurveLanes;  // the last pass of costCurves() reads up to 15 columns on
  // Every column up to `last` is written below; the padding's values reach only costs past D.
  patch->resize(static_cast<size_t>(window) * stride);
  const int last = first + columns - 1;
  // Columns with both neighbours inside the image: straight from the rows; the image's first
  // and last columns (replicated border) one at a time; columns outside the image 0 (they
  // belong to disparities that are not searched there).
  const int lo = std::max(first, 1), hi = std::min(last, W - 2);
  for (int j = 0; j < window; ++j) {
    const int yy = y - r + j;
    uint16_t* out = patch->data() + static_cast<size_t>(j) * stride - first;  // out[column]
    const uint8_t* a = grey.ptr<uint8_t>(std::max(yy - 1, 0));
    const uint8_t* b = grey.ptr<uint8_t>(yy);
    const uint8_t* c = grey.ptr<uint8_t>(std::min(yy + 1, H - 1));
    if (sobel) {
      for (int column = lo; column <= hi; ++column) {
        const int g = (a[column + 1] - a[column - 1]) + 2 * (b[column + 1] - b[column - 1]) +
                      (c[column + 1] - c[column - 1]);
        out[column] = static_cast<uint16_t>(std::min(std::max(g, -cap), cap) + cap);
      }
    } else {
      for (int column = lo; column <= hi; ++column) out[column] = b[column];
    }
    for (int column = first; column < std::min(0, last + 1); ++column) out[column] = 0;
    for (int column = std::max(first, W); column <= last; ++column) out[column] = 0;
    for (const int edge : {0, W - 1}) {
      if (edge >= first && edge <= last) out[edge] = static_cast<uint16_t>(filteredAt(grey, o, edge, yy));
    }
  }
}

SampleVerifier::Pixel SampleVerifier::recompute(const cv::Mat& left, const cv::Mat& right, const MatcherOptions& o,
                                                int x, int y) {
  const int W = left.cols, window = o.window_size, r = window / 2;
  const int D = o.disparity_range, dmin = o.min_disparity, dmax = dmin + D - 1;
  // Patches: the left one over every column a cost of the pixel or of the right view at its
  // column reads, the right one likewise.
  const int lo_shift = std::min(0, dmin), hi_shift = std::max(0, dmax);
  const int columns = window + hi_shift - lo_shift;
  left_costs_.resize(D);
  reversed_costs_.resize(D + kCurveLanes);
  right_costs_.resize(D + kCurveLanes);
  fillPatch(left, o, y, x - r + lo_shift, columns, &left_patch_);
  fillPatch(right, o, y, x - r - hi_shift, columns, &right_patch_);
  costCurves(left_patch_.data(), right_patch_.data(), columns + kCurveLanes, window, lo_shift, hi_shift, dmin, D,
             reversed_costs_.data(), right_costs_.data());
  for (int k = 0; k < D; ++k) left_costs_[k] = reversed_costs_[D - 1 - k];
  auto inside = [&](int column) { return column >= r && column <= W - 1 - r; };
  int best = -1, second = -1, view = -1;
  for (int k = 0; k < D; ++k) {
    if (inside(x - (dmin + k)) && (best < 0 || left_costs_[k] < left_costs_[best])) best = k;
    if (inside(x + dmin + k) && (view < 0 || right_costs_[k] < right_costs_[view])) view = k;
  }
  for (int k = 0; best >= 0 && k < D; ++k) {
    if (inside(x - (dmin + k)) && std::abs(k - best) >= 2 && (second < 0 || left_costs_[k] < left_costs_[second])) {
      second = k;
    }
  }
  auto costAt = [&](int k) -> Cost {
    return k >= 0 && k < D && inside(x - (dmin + k)) ? static_cast<Cost>(left_costs_[k]) : kMaxCost;
  };
  auto disparityOf = [&](int k) { return k < 0 ? kInvalidDisparity16 : static_cast<int16_t>(dmin + k); };
  Pixel p;
  p.best = disparityOf(best);
  p.best_cost = best < 0 ? kMaxCost : costAt(best);
  p.second = disparityOf(second);
  p.second_cost = second < 0 ? kMaxCost : costAt(second);
  p.right = disparityOf(view);
  p.disparity = best < 0 ? kInvalidDisparity16
                         : refineSubpixel(dmin + best, costAt(best - 1), p.best_cost, costAt(best + 1), o.subpixel);
  return p;
}

namespace {

// Counts a difference; the first one goes to `reason`.
bool same(long expected, long found, const char* plane, int x, int y, int* wrong, std::string* reason) {
  if (expected == found) return true;
  if (*wrong == 0 && reason) {
    char text[160];
    std::snprintf(text, sizeof(text), "pixel (%d, %d): %s %ld on the device, %ld recomputed on the host", x, y, plane,
                  found, expected);
    *reason = text;
  }
  ++*wrong;
  return false;
}

}  // namespace

int SampleVerifier::verify(const cv::Mat& left, const cv::Mat& right, const MatcherOptions& o,
                           const MatchingEvidence& e, uint32_t seed, int pixels, std::string* reason) {
  if (pixels <= 0 || left.cols < o.window_size || left.rows < o.window_size) return 0;
  SamplePositions positions(seed, left.cols, left.rows, o.window_size / 2);
  int wrong = 0;
  for (int n = 0, x, y; n < pixels; ++n) {
    positions.next(&x, &y);
    const Pixel p = recompute(left, right, o, x, y);
    same(p.best, e.best_disparity.ptr<int16_t>(y)[x], "best disparity", x, y, &wrong, reason) &&
        same(p.best_cost, e.best_cost.ptr<Cost>(y)[x], "best cost", x, y, &wrong, reason) &&
        same(p.second, e.second_disparity.ptr<int16_t>(y)[x], "second disparity", x, y, &wrong, reason) &&
        same(p.second_cost, e.second_cost.ptr<Cost>(y)[x], "second cost", x, y, &wrong, reason) &&
        same(p.right, e.right_disparity.ptr<int16_t>(y)[x], "right-view disparity", x, y, &wrong, reason) &&
        same(p.disparity, e.disparity.ptr<int16_t>(y)[x], "disparity", x, y, &wrong, reason);
  }
  return wrong;
}

int SampleVerifier::verifyCompact(const cv::Mat& left, const cv::Mat& right, const MatcherOptions& o,
                                  const CompactChecks& checks, const cv::Mat& disparity, uint32_t seed, int pixels,
                                  std::string* reason, const cv::Range& rows) {
  if (pixels <= 0 || left.cols < o.window_size || left.rows < o.window_size) return 0;
  const CostThresholds thresholds = costThresholds(checks.cost_low, checks.cost_high, o.window_size);
  const int64_t factor = kUniquenessRatioOne + uniquenessRatioSteps(checks.uniqueness_ratio);
  const bool all = rows == cv::Range::all();
  SamplePositions positions(seed, left.cols, left.rows, o.window_size / 2, all ? 0 : rows.start,
                            all ? left.rows : rows.end);
  if (positions.empty()) return 0;
  int wrong = 0;
  for (int n = 0, x, y; n < pixels; ++n) {
    positions.next(&x, &y);
    const Pixel p = recompute(left, right, o, x, y);
    bool valid = p.best != kInvalidDisparity16;
    if (valid && checks.left_right) {
      // the right view at x - d: that column's own curve (x - d is a candidate column)
      const int16_t view = recompute(left, right, o, x - p.best, y).right;
      valid = view != kInvalidDisparity16 && std::abs(view - p.best) <= checks.left_right_max_diff;
    }
    if (valid && checks.uniqueness && p.second_cost != kMaxCost) {
      valid = static_cast<int64_t>(p.second_cost) * kUniquenessRatioOne >= static_cast<int64_t>(p.best_cost) * factor;
    }
    if (valid && checks.cost_thresholds) valid = p.best_cost >= thresholds.low && p.best_cost <= thresholds.high;
    same(valid ? p.disparity : kInvalidDisparity16, disparity.ptr<int16_t>(y)[x], "compact disparity", x, y, &wrong,
         reason);
  }
  return wrong;
}

}  // namespace fpga
}  // namespace embedded_stereo
