// Speckle filter as OpenCV's StereoBM/StereoSGBM use it, on a keep mask and the fixed-point
// disparity, with buffers reused between frames.
#pragma once

#include <cstdint>
#include <vector>

#include <opencv2/core.hpp>

namespace embedded_stereo {

class SpeckleFilter {
 public:
  // Removes (keep = 0) every 4-connected region of kept pixels (keep != 0) whose neighbours'
  // disparities differ by at most max_diff_fixed (units of 1/kSubpixelScale pixel) and that
  // has at most max_size pixels (StereoBM's rule: count <= speckleWindowSize).
  // disparity_fixed: CV_16SC1; keep: CV_8UC1 of the same size (modified). Returns the number
  // of pixels removed. No allocation once the buffers have the image's size.
  int apply(const cv::Mat& disparity_fixed, int max_size, int max_diff_fixed, cv::Mat* keep);

 private:
  // Copies with a one-pixel border (state 0) so that region growing needs no bounds checks.
  std::vector<uint8_t> state_;      // 0 not kept / border, 1 kept, 2 visited, 3 removed
  std::vector<int16_t> disparity_;
  std::vector<int> queue_;          // padded indices of the region being grown
};

}  // namespace embedded_stereo
