// Fill (replacement) strategies of thesis Figure 6-12 for pixels without a disparity.
#pragma once

#include <vector>

#include <opencv2/core.hpp>

#include "embedded_stereo/core/confidence_options.h"

namespace embedded_stereo {

// Replaces the pixels that are not measured by a value derived from measured ones
// (FillStrategy documents each rule). Buffers are reused: no allocation per frame once sized.
class DisparityFill {
 public:
  // disparity: CV_32FC1 pixels (values at measured pixels are the sources; others are
  // overwritten where the strategy finds a value, left as they are otherwise).
  // measured: CV_8UC1, != 0 for source pixels. filled: CV_8UC1 output, 255 where a value was
  // written, 0 elsewhere. window_size: the weighted fill's odd window side.
  // Returns the number of filled pixels. kInvalidate fills nothing.
  int apply(FillStrategy strategy, int window_size, const cv::Mat& measured, cv::Mat* disparity,
            cv::Mat* filled);

 private:
  int fillPrevious(const cv::Mat& measured, cv::Mat* disparity, cv::Mat* filled);
  int fillBackground(const cv::Mat& measured, cv::Mat* disparity, cv::Mat* filled);
  int fillNearest(const cv::Mat& measured, cv::Mat* disparity, cv::Mat* filled);
  int fillNearestDiagonal(const cv::Mat& measured, cv::Mat* disparity, cv::Mat* filled);
  int fillWeighted(int window_size, const cv::Mat& measured, cv::Mat* disparity, cv::Mat* filled);

  cv::Mat int_plane_;            // CV_32SC1: nearest row per column / diagonal distance
  cv::Mat float_planes_[2];      // CV_32FC1: weighted sums
  std::vector<int> row_a_, row_b_, row_c_, row_d_;      // per-row work
  std::vector<float> val_a_, val_b_, val_c_, val_d_;    // per-row work
  std::vector<float> weights_;
};

}  // namespace embedded_stereo
