// Nearest fill: every unmeasured pixel takes the value of the Euclidean-nearest measured
// pixel, found exactly with the separable distance transform of Felzenszwalb & Huttenlocher
// (column pass, then the lower envelope of parabolas per row), keeping the argmin.
#include <atomic>
#include <limits>
#include <vector>

#include "embedded_stereo/core/confidence/disparity_fill.h"

namespace embedded_stereo {

int DisparityFill::fillNearest(const cv::Mat& measured, cv::Mat* disparity, cv::Mat* filled) {
  const int rows = measured.rows, cols = measured.cols;
  // Column pass: nearest[y][x] = row of the nearest measured pixel in column x, -1 if none
  // (ties: the upper one), and value[y][x] its disparity (so that the row pass reads one row).
  int_plane_.create(rows, cols, CV_32SC1);
  cv::Mat& value_plane = float_planes_[0];
  value_plane.create(rows, cols, CV_32FC1);
  for (int y = 0; y < rows; ++y) {
    const uint8_t* m = measured.ptr<uint8_t>(y);
    const float* d = disparity->ptr<float>(y);
    int* nearest = int_plane_.ptr<int>(y);
    float* value = value_plane.ptr<float>(y);
    if (y == 0) {
      for (int x = 0; x < cols; ++x) {
        nearest[x] = m[x] ? 0 : -1;
        value[x] = d[x];
      }
      continue;
    }
    const int* above = int_plane_.ptr<int>(y - 1);
    const float* above_value = value_plane.ptr<float>(y - 1);
    for (int x = 0; x < cols; ++x) {
      nearest[x] = m[x] ? y : above[x];
      value[x] = m[x] ? d[x] : above_value[x];
    }
  }
  row_a_.assign(cols, -1);     // nearest measured row at or below, per column
  val_a_.assign(cols, 0.0f);   // and its disparity
  for (int y = rows - 1; y >= 0; --y) {
    const uint8_t* m = measured.ptr<uint8_t>(y);
    const float* d = disparity->ptr<float>(y);
    int* nearest = int_plane_.ptr<int>(y);
    float* value = value_plane.ptr<float>(y);
    for (int x = 0; x < cols; ++x) {
      if (m[x]) {
        row_a_[x] = y;
        val_a_[x] = d[x];
      }
      const int below = row_a_[x];
      if (below >= 0 && (nearest[x] < 0 || below - y < y - nearest[x])) {
        nearest[x] = below;
        value[x] = val_a_[x];
      }
    }
  }

  // Row pass (rows in parallel): lower envelope of f(q) = (y - nearest[y][q])^2 + (x - q)^2
  // over the columns q that have a measured pixel.
  std::atomic<int> total{0};
  const cv::Mat& nearest_rows = int_plane_;
  cv::parallel_for_(cv::Range(0, rows), [&](const cv::Range& range) {
    // Per-thread envelope (allocated once per thread and width).
    thread_local std::vector<int> envelope_columns;
    thread_local std::vector<double> envelope_starts;
    envelope_columns.resize(cols);
    envelope_starts.resize(cols + 1);
    int* v = envelope_columns.data();
    double* z = envelope_starts.data();
    const double inf = std::numeric_limits<double>::infinity();
    int count = 0;
    for (int y = range.start; y < range.end; ++y) {
      const int* nearest = nearest_rows.ptr<int>(y);
      auto height = [&](int q) {
        const double g = static_cast<double>(nearest[q] - y);
        return g * g + static_cast<double>(q) * q;
      };
      int k = -1;
      for (int q = 0; q < cols; ++q) {
        if (nearest[q] < 0) continue;  // column without any measured pixel
        double s = -inf;
        while (k >= 0) {
          const int p = v[k];
          s = (height(q) - height(p)) / (2.0 * (q - p));
          if (s > z[k]) break;
          --k;
        }
        ++k;
        v[k] = q;
        z[k] = k == 0 ? -inf : s;
        z[k + 1] = inf;
      }
      if (k < 0) continue;  // no measured pixel at all
      const uint8_t* m = measured.ptr<uint8_t>(y);
      const float* value = value_plane.ptr<float>(y);
      float* d = disparity->ptr<float>(y);
      uint8_t* f = filled->ptr<uint8_t>(y);
      int j = 0;
      for (int x = 0; x < cols; ++x) {
        while (z[j + 1] < x) ++j;
        if (m[x]) continue;
        d[x] = value[v[j]];
        f[x] = 255;
        ++count;
      }
    }
    total += count;
  });
  const int count = total.load();
  return count;
}

}  // namespace embedded_stereo
