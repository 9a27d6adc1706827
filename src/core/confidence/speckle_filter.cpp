#include "embedded_stereo/core/confidence/speckle_filter.h"

#include <algorithm>
#include <cstdlib>

namespace embedded_stereo {
namespace {
enum : uint8_t { kOff = 0, kKept = 1, kVisited = 2, kRemoved = 3 };
}  // namespace

int SpeckleFilter::apply(const cv::Mat& disparity_fixed, int max_size, int max_diff_fixed,
                         cv::Mat* keep) {
  const int rows = disparity_fixed.rows, cols = disparity_fixed.cols;
  CV_Assert(disparity_fixed.type() == CV_16SC1 && keep->type() == CV_8UC1 &&
            keep->size() == disparity_fixed.size());
  const int stride = cols + 2;
  const size_t padded = static_cast<size_t>(rows + 2) * stride;
  if (state_.size() != padded) {
    state_.assign(padded, kOff);
    disparity_.assign(padded, 0);
    queue_.resize(static_cast<size_t>(rows) * cols);
  }
  uint8_t* state = state_.data();
  int16_t* disparity = disparity_.data();
  for (int y = 0; y < rows; ++y) {
    const uint8_t* k = keep->ptr<uint8_t>(y);
    const int16_t* d = disparity_fixed.ptr<int16_t>(y);
    uint8_t* s = state + (y + 1) * stride + 1;
    for (int x = 0; x < cols; ++x) s[x] = k[x] ? kKept : kOff;
    std::copy(d, d + cols, disparity + (y + 1) * stride + 1);
  }

  int* queue = queue_.data();
  int removed = 0;
  const int neighbours[4] = {-1, 1, -stride, stride};
  for (int y = 1; y <= rows; ++y) {
    for (int p = y * stride + 1, end = y * stride + cols + 1; p < end; ++p) {
      if (state[p] != kKept) continue;
      // Breadth-first growth of the region of p; queue[0..tail) holds its pixels.
      int head = 0, tail = 0;
      queue[tail++] = p;
      state[p] = kVisited;
      while (head < tail) {
        const int q = queue[head++];
        const int d = disparity[q];
        for (int n : neighbours) {
          const int r = q + n;
          if (state[r] == kKept && std::abs(disparity[r] - d) <= max_diff_fixed) {
            state[r] = kVisited;
            queue[tail++] = r;
          }
        }
      }
      if (tail <= max_size) {
        for (int i = 0; i < tail; ++i) state[queue[i]] = kRemoved;
        removed += tail;
      }
    }
  }
  if (removed > 0) {
    for (int y = 0; y < rows; ++y) {
      uint8_t* k = keep->ptr<uint8_t>(y);
      const uint8_t* s = state + (y + 1) * stride + 1;
      for (int x = 0; x < cols; ++x) {
        if (s[x] == kRemoved) k[x] = 0;
      }
    }
  }
  return removed;
}

}  // namespace embedded_stereo
