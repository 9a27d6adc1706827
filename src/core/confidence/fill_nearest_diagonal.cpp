// Nearest-diagonal fill: every unmeasured pixel takes the nearest measured pixel along the
// four diagonal rays (up-left, up-right, down-left, down-right), distance in steps; on a tie
// the smaller disparity (the background). Two passes (down, up), each carrying two rays.
#include <algorithm>
#include <limits>

#include "embedded_stereo/core/confidence/disparity_fill.h"

namespace embedded_stereo {
namespace {

constexpr int kNone = std::numeric_limits<int>::max() / 2;

// Carries the rays of one vertical direction from row `prev` (distance/value per column of the
// ray coming from the left neighbour and from the right neighbour) into the current row and
// merges the candidates into best_distance / d.
void diagonalPass(const uint8_t* m, int cols, bool have_prev, const int* prev_from_left,
                  const float* prev_val_left, const int* prev_from_right,
                  const float* prev_val_right, int* from_left, float* val_left, int* from_right,
                  float* val_right, int* best_distance, float* d) {
  for (int x = 0; x < cols; ++x) {
    if (m[x]) {
      from_left[x] = from_right[x] = 0;
      val_left[x] = val_right[x] = d[x];
      continue;
    }
    from_left[x] = (have_prev && x > 0 && prev_from_left[x - 1] < kNone) ? prev_from_left[x - 1] + 1 : kNone;
    val_left[x] = from_left[x] < kNone ? prev_val_left[x - 1] : 0.0f;
    from_right[x] = (have_prev && x + 1 < cols && prev_from_right[x + 1] < kNone) ? prev_from_right[x + 1] + 1 : kNone;
    val_right[x] = from_right[x] < kNone ? prev_val_right[x + 1] : 0.0f;
    auto offer = [&](int distance, float value) {
      if (distance >= kNone) return;
      if (distance < best_distance[x] || (distance == best_distance[x] && value < d[x])) {
        best_distance[x] = distance;
        d[x] = value;
      }
    };
    offer(from_left[x], val_left[x]);
    offer(from_right[x], val_right[x]);
  }
}

}  // namespace

int DisparityFill::fillNearestDiagonal(const cv::Mat& measured, cv::Mat* disparity,
                                       cv::Mat* filled) {
  const int rows = measured.rows, cols = measured.cols;
  int_plane_.create(rows, cols, CV_32SC1);
  int_plane_.setTo(kNone);
  for (auto* r : {&row_a_, &row_b_, &row_c_, &row_d_}) r->assign(cols, kNone);
  for (auto* r : {&val_a_, &val_b_, &val_c_, &val_d_}) r->assign(cols, 0.0f);
  // a/b: previous row's rays from the left/right; c/d: this row's. Downward pass first.
  for (int pass = 0; pass < 2; ++pass) {
    for (int i = 0; i < rows; ++i) {
      const int y = pass == 0 ? i : rows - 1 - i;
      diagonalPass(measured.ptr<uint8_t>(y), cols, i > 0, row_a_.data(), val_a_.data(),
                   row_b_.data(), val_b_.data(), row_c_.data(), val_c_.data(), row_d_.data(),
                   val_d_.data(), int_plane_.ptr<int>(y), disparity->ptr<float>(y));
      row_a_.swap(row_c_);
      val_a_.swap(val_c_);
      row_b_.swap(row_d_);
      val_b_.swap(val_d_);
    }
  }
  int count = 0;
  for (int y = 0; y < rows; ++y) {
    const int* distance = int_plane_.ptr<int>(y);
    const uint8_t* m = measured.ptr<uint8_t>(y);
    uint8_t* f = filled->ptr<uint8_t>(y);
    for (int x = 0; x < cols; ++x) {
      if (!m[x] && distance[x] < kNone) {
        f[x] = 255;
        ++count;
      }
    }
  }
  return count;
}

}  // namespace embedded_stereo
