#include "embedded_stereo/core/prefilter.h"

#include <algorithm>
#include <type_traits>

#include <opencv2/core.hpp>
#include <opencv2/core/hal/intrin.hpp>

namespace embedded_stereo {
namespace {

// Scratch of the calling thread, reused between frames (no allocation once sized).
struct PrefilterScratch {
  cv::Mat padded;      // input with a replicated 2-pixel border, input type
  cv::Mat horizontal;  // CV_32SC1 horizontal pass of the Gaussian
};

PrefilterScratch& scratch() {
  thread_local PrefilterScratch s;
  return s;
}

// The plain loops below are written for the compiler's auto-vectoriser (no branches, no
// clamped indices): borders come from the replicated padding.

template <typename T>
void gaussian(const cv::Mat& p, cv::Mat* out) {
  cv::Mat& h = scratch().horizontal;
  h.create(p.rows, out->cols, CV_32SC1);
  for (int y = 0; y < p.rows; ++y) {
    const T* in = p.ptr<T>(y);
    int* hr = h.ptr<int>(y);
    for (int x = 0; x < h.cols; ++x) {
      hr[x] = in[x] + 4 * in[x + 1] + 6 * in[x + 2] + 4 * in[x + 3] + in[x + 4];
    }
  }
  for (int y = 0; y < out->rows; ++y) {
    const int* r0 = h.ptr<int>(y);
    const int* r1 = h.ptr<int>(y + 1);
    const int* r2 = h.ptr<int>(y + 2);
    const int* r3 = h.ptr<int>(y + 3);
    const int* r4 = h.ptr<int>(y + 4);
    T* o = out->ptr<T>(y);
    for (int x = 0; x < out->cols; ++x) {
      o[x] = static_cast<T>((r0[x] + 4 * r1[x] + 6 * r2[x] + 4 * r3[x] + r4[x] + 128) >> 8);
    }
  }
}

template <typename T>
void laplacianOfGaussian(const cv::Mat& p, cv::Mat* out) {
  // Thesis Figure 5-1:  0  0 -1  0  0 / 0 -1 -2 -1  0 / -1 -2 16 -2 -1 / ... (symmetric).
  const int mid = std::is_same<T, uint8_t>::value ? 128 : 32768;
  const int hi = std::is_same<T, uint8_t>::value ? 255 : 65535;
  for (int y = 0; y < out->rows; ++y) {
    const T* r0 = p.ptr<T>(y);
    const T* r1 = p.ptr<T>(y + 1);
    const T* r2 = p.ptr<T>(y + 2);
    const T* r3 = p.ptr<T>(y + 3);
    const T* r4 = p.ptr<T>(y + 4);
    T* o = out->ptr<T>(y);
    for (int x = 0; x < out->cols; ++x) {
      const int sum = 16 * r2[x + 2] -
                      (r0[x + 2] + r4[x + 2] + r2[x] + r2[x + 4]) -
                      (r1[x + 1] + r1[x + 3] + r3[x + 1] + r3[x + 3]) -
                      2 * (r1[x + 2] + r3[x + 2] + r2[x + 1] + r2[x + 3]);
      o[x] = static_cast<T>(std::min(std::max(mid + (sum >> 3), 0), hi));
    }
  }
}

// 8-bit rows with universal intrinsics (int16 arithmetic: |response| <= 1020); returns the
// first column left to the scalar loop.
int sobelXRow8(const uint8_t* a, const uint8_t* b, const uint8_t* c, int cap, int cols, uint8_t* o) {
  int x = 0;
#if CV_SIMD
  const int n = cv::v_int16::nlanes;
  const cv::v_int16 vcap = cv::vx_setall_s16(static_cast<int16_t>(cap));
  const cv::v_int16 vneg = cv::vx_setall_s16(static_cast<int16_t>(-cap));
  auto load = [](const uint8_t* p) { return cv::v_reinterpret_as_s16(cv::vx_load_expand(p)); };
  auto response = [&](int i) {
    const cv::v_int16 g = (load(a + i + 2) - load(a + i)) + (load(b + i + 2) - load(b + i)) +
                          (load(b + i + 2) - load(b + i)) + (load(c + i + 2) - load(c + i));
    return cv::v_min(cv::v_max(g, vneg), vcap) + vcap;
  };
  for (; x + 2 * n <= cols; x += 2 * n) cv::v_store(o + x, cv::v_pack_u(response(x), response(x + n)));
#endif
  (void)a, (void)b, (void)c, (void)cap, (void)o;
  return x;
}

template <typename T>
void sobelX(const cv::Mat& p, int cap, cv::Mat* out) {
  for (int y = 0; y < out->rows; ++y) {
    const T* a = p.ptr<T>(y + 1) + 1;
    const T* b = p.ptr<T>(y + 2) + 1;
    const T* c = p.ptr<T>(y + 3) + 1;
    T* o = out->ptr<T>(y);
    int x = 0;
    if (std::is_same<T, uint8_t>::value) {
      x = sobelXRow8(reinterpret_cast<const uint8_t*>(a), reinterpret_cast<const uint8_t*>(b),
                     reinterpret_cast<const uint8_t*>(c), cap, out->cols, reinterpret_cast<uint8_t*>(o));
    }
    for (; x < out->cols; ++x) {
      const int g = (a[x + 2] - a[x]) + 2 * (b[x + 2] - b[x]) + (c[x + 2] - c[x]);
      o[x] = static_cast<T>(std::min(std::max(g, -cap), cap) + cap);
    }
  }
}

template <typename T>
void run(const cv::Mat& grey, Prefilter prefilter, int cap, cv::Mat* out) {
  cv::Mat& p = scratch().padded;
  p.create(grey.rows + 4, grey.cols + 4, grey.type());
  // ISOLATED: an ROI input must not borrow pixels from outside itself.
  cv::copyMakeBorder(grey, p, 2, 2, 2, 2, cv::BORDER_REPLICATE | cv::BORDER_ISOLATED);
  switch (prefilter) {
    case Prefilter::kGaussian: gaussian<T>(p, out); break;
    case Prefilter::kLoG: laplacianOfGaussian<T>(p, out); break;
    case Prefilter::kSobelX: sobelX<T>(p, cap, out); break;
    case Prefilter::kNone: break;
  }
}

}  // namespace

cv::Mat applyPrefilter(const cv::Mat& image, Prefilter prefilter, int prefilter_cap,
                       cv::Mat* buffer) {
  CV_Assert(image.type() == CV_8UC1 || image.type() == CV_16UC1);
  if (prefilter == Prefilter::kNone) return image;
  const cv::Mat grey = image;                        // keeps the input if `buffer` aliases it
  if (buffer->data == grey.data) buffer->release();  // never filter in place
  buffer->create(grey.size(), grey.type());
  if (grey.depth() == CV_8U) {
    run<uint8_t>(grey, prefilter, prefilter_cap, buffer);
  } else {
    // 16-bit data: the x-Sobel clamp scales with the 8 extra bits.
    run<uint16_t>(grey, prefilter, prefilter_cap * 256, buffer);
  }
  return *buffer;
}

}  // namespace embedded_stereo
