#include "embedded_stereo/core/prefilter.h"

#include <algorithm>
#include <type_traits>

#include <opencv2/core.hpp>

namespace embedded_stereo {
namespace {

// Replicated-border copy of `grey` with a 2-pixel margin, as int32 (reused per thread).
const cv::Mat& paddedInt(const cv::Mat& grey) {
  thread_local cv::Mat padded;
  padded.create(grey.rows + 4, grey.cols + 4, CV_32SC1);
  for (int y = 0; y < padded.rows; ++y) {
    const int sy = std::clamp(y - 2, 0, grey.rows - 1);
    int* out = padded.ptr<int>(y);
    for (int x = 0; x < padded.cols; ++x) {
      const int sx = std::clamp(x - 2, 0, grey.cols - 1);
      out[x] = grey.depth() == CV_8U ? grey.ptr<uint8_t>(sy)[sx] : grey.ptr<uint16_t>(sy)[sx];
    }
  }
  return padded;
}

template <typename T>
void gaussian(const cv::Mat& p, cv::Mat* out) {
  static constexpr int k[5] = {1, 4, 6, 4, 1};
  thread_local cv::Mat horizontal;
  horizontal.create(p.rows, p.cols - 4, CV_32SC1);
  for (int y = 0; y < p.rows; ++y) {
    const int* in = p.ptr<int>(y);
    int* h = horizontal.ptr<int>(y);
    for (int x = 0; x < horizontal.cols; ++x) {
      h[x] = in[x] + 4 * in[x + 1] + 6 * in[x + 2] + 4 * in[x + 3] + in[x + 4];
    }
  }
  for (int y = 0; y < out->rows; ++y) {
    T* o = out->ptr<T>(y);
    for (int x = 0; x < out->cols; ++x) {
      int sum = 0;
      for (int i = 0; i < 5; ++i) sum += k[i] * horizontal.ptr<int>(y + i)[x];
      o[x] = static_cast<T>((sum + 128) >> 8);
    }
  }
}

template <typename T>
void laplacianOfGaussian(const cv::Mat& p, cv::Mat* out) {
  // Thesis Figure 5-1.
  static constexpr int k[5][5] = {{0, 0, -1, 0, 0},
                                  {0, -1, -2, -1, 0},
                                  {-1, -2, 16, -2, -1},
                                  {0, -1, -2, -1, 0},
                                  {0, 0, -1, 0, 0}};
  const int mid = std::is_same<T, uint8_t>::value ? 128 : 32768;
  const int hi = std::is_same<T, uint8_t>::value ? 255 : 65535;
  for (int y = 0; y < out->rows; ++y) {
    T* o = out->ptr<T>(y);
    for (int x = 0; x < out->cols; ++x) {
      int sum = 0;
      for (int j = 0; j < 5; ++j) {
        const int* in = p.ptr<int>(y + j) + x;
        for (int i = 0; i < 5; ++i) sum += k[j][i] * in[i];
      }
      o[x] = static_cast<T>(std::clamp(mid + (sum >> 3), 0, hi));
    }
  }
}

template <typename T>
void sobelX(const cv::Mat& p, int cap, cv::Mat* out) {
  for (int y = 0; y < out->rows; ++y) {
    const int* a = p.ptr<int>(y + 1) + 1;
    const int* b = p.ptr<int>(y + 2) + 1;
    const int* c = p.ptr<int>(y + 3) + 1;
    T* o = out->ptr<T>(y);
    for (int x = 0; x < out->cols; ++x) {
      const int g = (a[x + 2] - a[x]) + 2 * (b[x + 2] - b[x]) + (c[x + 2] - c[x]);
      o[x] = static_cast<T>(std::clamp(g, -cap, cap) + cap);
    }
  }
}

template <typename T>
void run(const cv::Mat& grey, Prefilter prefilter, int cap, cv::Mat* out) {
  const cv::Mat& p = paddedInt(grey);
  switch (prefilter) {
    case Prefilter::kGaussian: gaussian<T>(p, out); break;
    case Prefilter::kLoG: laplacianOfGaussian<T>(p, out); break;
    case Prefilter::kSobelX: sobelX<T>(p, cap, out); break;
    case Prefilter::kNone: break;
  }
}

}  // namespace

void applyPrefilter(const cv::Mat& grey, Prefilter prefilter, int prefilter_cap, cv::Mat* out) {
  CV_Assert(grey.type() == CV_8UC1 || grey.type() == CV_16UC1);
  if (prefilter == Prefilter::kNone) {
    *out = grey;
    return;
  }
  if (out->data == grey.data) out->release();  // never filter in place
  out->create(grey.size(), grey.type());
  if (grey.depth() == CV_8U) {
    run<uint8_t>(grey, prefilter, prefilter_cap, out);
  } else {
    // 16-bit data: the x-Sobel clamp scales with the 8 extra bits.
    run<uint16_t>(grey, prefilter, prefilter_cap * 256, out);
  }
}

}  // namespace embedded_stereo
