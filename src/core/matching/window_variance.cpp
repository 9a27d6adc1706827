#include <cmath>

#include "embedded_stereo/core/sad_matcher.h"

namespace embedded_stereo {

// Running sums of v and v^2 down each column, then across the window (integers: exact).
void computeWindowVariance(const cv::Mat& grey, int window_size, cv::Mat* variance) {
  CV_Assert(grey.type() == CV_8UC1 || grey.type() == CV_16UC1);
  const int W = grey.cols, H = grey.rows, r = window_size / 2;
  const double n = static_cast<double>(window_size) * window_size;
  variance->create(H, W, CV_32FC1);
  variance->setTo(std::numeric_limits<float>::quiet_NaN());
  if (W < window_size || H < window_size) return;
  thread_local std::vector<int64_t> col_sum, col_sq;
  col_sum.assign(W, 0);
  col_sq.assign(W, 0);
  auto value = [&](int y, int x) -> int64_t {
    return grey.depth() == CV_8U ? grey.ptr<uint8_t>(y)[x] : grey.ptr<uint16_t>(y)[x];
  };
  for (int y = 0; y < H; ++y) {
    for (int x = 0; x < W; ++x) {
      const int64_t v = value(y, x);
      col_sum[x] += v;
      col_sq[x] += v * v;
      if (y >= window_size) {
        const int64_t o = value(y - window_size, x);
        col_sum[x] -= o;
        col_sq[x] -= o * o;
      }
    }
    if (y < window_size - 1) continue;
    const int cy = y - r;
    float* out = variance->ptr<float>(cy);
    int64_t s = 0, q = 0;
    for (int x = 0; x < W; ++x) {
      s += col_sum[x];
      q += col_sq[x];
      if (x >= window_size) {
        s -= col_sum[x - window_size];
        q -= col_sq[x - window_size];
      }
      if (x >= window_size - 1) {
        const double mean = s / n;
        out[x - r] = static_cast<float>(q / n - mean * mean);
      }
    }
  }
}

}  // namespace embedded_stereo
