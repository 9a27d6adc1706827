// Dispatch of the fill strategies and the two scanline ones (previous, background).
#include "embedded_stereo/core/confidence/disparity_fill.h"

#include <algorithm>

namespace embedded_stereo {

int DisparityFill::apply(FillStrategy strategy, int window_size, const cv::Mat& measured,
                         cv::Mat* disparity, cv::Mat* filled) {
  CV_Assert(measured.type() == CV_8UC1 && disparity->type() == CV_32FC1 &&
            measured.size() == disparity->size());
  filled->create(measured.size(), CV_8UC1);
  filled->setTo(0);
  switch (strategy) {
    case FillStrategy::kInvalidate: return 0;
    case FillStrategy::kPrevious: return fillPrevious(measured, disparity, filled);
    case FillStrategy::kNearest: return fillNearest(measured, disparity, filled);
    case FillStrategy::kNearestDiagonal: return fillNearestDiagonal(measured, disparity, filled);
    case FillStrategy::kWeighted: return fillWeighted(window_size, measured, disparity, filled);
    case FillStrategy::kBackground: return fillBackground(measured, disparity, filled);
  }
  return 0;
}

int DisparityFill::fillPrevious(const cv::Mat& measured, cv::Mat* disparity, cv::Mat* filled) {
  int count = 0;
  for (int y = 0; y < measured.rows; ++y) {
    const uint8_t* m = measured.ptr<uint8_t>(y);
    float* d = disparity->ptr<float>(y);
    uint8_t* f = filled->ptr<uint8_t>(y);
    int first = -1;
    float previous = 0.0f;
    for (int x = 0; x < measured.cols; ++x) {
      if (m[x]) {
        if (first < 0) first = x;
        previous = d[x];
      } else if (first >= 0) {
        d[x] = previous;
        f[x] = 255;
        ++count;
      }
    }
    // Pixels before the first measured one of the row take that one.
    for (int x = 0; x < first; ++x) {
      d[x] = d[first];
      f[x] = 255;
      ++count;
    }
  }
  return count;
}

int DisparityFill::fillBackground(const cv::Mat& measured, cv::Mat* disparity, cv::Mat* filled) {
  int count = 0;
  const int cols = measured.cols;
  for (int y = 0; y < measured.rows; ++y) {
    const uint8_t* m = measured.ptr<uint8_t>(y);
    float* d = disparity->ptr<float>(y);
    uint8_t* f = filled->ptr<uint8_t>(y);
    int x = 0;
    while (x < cols) {
      if (m[x]) {
        ++x;
        continue;
      }
      const int begin = x;  // gap [begin, end)
      while (x < cols && !m[x]) ++x;
      const int end = x;
      const bool has_left = begin > 0, has_right = end < cols;
      if (!has_left && !has_right) break;  // nothing measured on this row
      float value;
      if (has_left && has_right) {
        value = std::min(d[begin - 1], d[end]);
      } else {
        value = has_left ? d[begin - 1] : d[end];
      }
      for (int i = begin; i < end; ++i) {
        d[i] = value;
        f[i] = 255;
      }
      count += end - begin;
    }
  }
  return count;
}

}  // namespace embedded_stereo
