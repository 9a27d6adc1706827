// Hand-made MatchingEvidence for the confidence tests: every plane set to a consistent,
// confidently matched state that a test then edits pixel by pixel.
#pragma once

#include <cmath>

#include <opencv2/core.hpp>

#include "embedded_stereo/core/matching_evidence.h"

namespace embedded_stereo {
namespace testing_support {

// Every pixel matched at integer disparity `d` with best cost 100 and a far worse second
// best (cost 1000 at d + 5); right view consistent (right_disparity = d); window 5x5.
inline MatchingEvidence uniformEvidence(int rows, int cols, int d) {
  MatchingEvidence e;
  e.create(rows, cols);
  e.disparity.setTo(d * kSubpixelScale);
  e.best_disparity.setTo(d);
  e.best_cost.setTo(100);
  e.second_disparity.setTo(d + 5);
  e.second_cost.setTo(1000);
  e.right_disparity.setTo(d);
  e.min_disparity = 0;
  e.disparity_range = 16;
  e.window_size = 5;
  e.backend = "test";
  return e;
}

// Marks pixel (x, y) as unmatched in every plane.
inline void setUnmatched(MatchingEvidence* e, int x, int y) {
  e->disparity.at<int16_t>(y, x) = kInvalidDisparity16;
  e->best_disparity.at<int16_t>(y, x) = kInvalidDisparity16;
  e->best_cost.at<Cost>(y, x) = kMaxCost;
  e->second_disparity.at<int16_t>(y, x) = kInvalidDisparity16;
  e->second_cost.at<Cost>(y, x) = kMaxCost;
}

// Number of finite values in a CV_32FC1 image.
inline int countFinite(const cv::Mat& m) {
  int n = 0;
  for (int y = 0; y < m.rows; ++y) {
    for (int x = 0; x < m.cols; ++x) n += std::isfinite(m.at<float>(y, x)) ? 1 : 0;
  }
  return n;
}

}  // namespace testing_support
}  // namespace embedded_stereo
