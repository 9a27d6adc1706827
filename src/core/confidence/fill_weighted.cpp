// Weighted fill: normalised convolution. Every unmeasured pixel takes
//   sum(w * d * measured) / sum(w * measured)
// over the window_size square centred on it, w = separable Gaussian with sigma = radius / 2
// (at least 0.5). Pixels with no measured pixel in the window stay as they are.
#include <algorithm>
#include <cmath>

#include "embedded_stereo/core/confidence/disparity_fill.h"

namespace embedded_stereo {

int DisparityFill::fillWeighted(int window_size, const cv::Mat& measured, cv::Mat* disparity,
                                cv::Mat* filled) {
  const int rows = measured.rows, cols = measured.cols;
  const int radius = window_size / 2;
  const double sigma = std::max(0.5, radius / 2.0);
  weights_.resize(2 * radius + 1);
  for (int i = -radius; i <= radius; ++i) {
    weights_[i + radius] = static_cast<float>(std::exp(-(i * i) / (2.0 * sigma * sigma)));
  }
  cv::Mat& sum = float_planes_[0];
  cv::Mat& weight = float_planes_[1];
  sum.create(rows, cols, CV_32FC1);
  weight.create(rows, cols, CV_32FC1);
  // Horizontal pass over the measured pixels.
  for (int y = 0; y < rows; ++y) {
    const uint8_t* m = measured.ptr<uint8_t>(y);
    const float* d = disparity->ptr<float>(y);
    float* s = sum.ptr<float>(y);
    float* w = weight.ptr<float>(y);
    for (int x = 0; x < cols; ++x) {
      float acc = 0.0f, acc_w = 0.0f;
      const int lo = std::max(0, x - radius), hi = std::min(cols - 1, x + radius);
      for (int i = lo; i <= hi; ++i) {
        if (!m[i]) continue;
        const float wi = weights_[i - x + radius];
        acc += wi * d[i];
        acc_w += wi;
      }
      s[x] = acc;
      w[x] = acc_w;
    }
  }
  // Vertical pass, written only at unmeasured pixels.
  val_a_.resize(cols);
  val_b_.resize(cols);
  int count = 0;
  for (int y = 0; y < rows; ++y) {
    std::fill(val_a_.begin(), val_a_.end(), 0.0f);
    std::fill(val_b_.begin(), val_b_.end(), 0.0f);
    const int lo = std::max(0, y - radius), hi = std::min(rows - 1, y + radius);
    for (int j = lo; j <= hi; ++j) {
      const float wj = weights_[j - y + radius];
      const float* s = sum.ptr<float>(j);
      const float* w = weight.ptr<float>(j);
      for (int x = 0; x < cols; ++x) {
        val_a_[x] += wj * s[x];
        val_b_[x] += wj * w[x];
      }
    }
    const uint8_t* m = measured.ptr<uint8_t>(y);
    float* d = disparity->ptr<float>(y);
    uint8_t* f = filled->ptr<uint8_t>(y);
    for (int x = 0; x < cols; ++x) {
      if (m[x] || !(val_b_[x] > 0.0f)) continue;
      d[x] = val_a_[x] / val_b_[x];
      f[x] = 255;
      ++count;
    }
  }
  return count;
}

}  // namespace embedded_stereo
