// The FPGA offload section of stereo_benchmark (see fpga_offload.cpp).
#pragma once

#include <functional>
#include <vector>

#include <opencv2/core.hpp>

namespace embedded_stereo {

struct FpgaCase {
  const char* label;
  int width, height, disparity_range, window_size;
  bool defaults;  // config/default.yaml's prefilter and subpixel; else plain SAD
};

// Prints the table; `make_pair(width, height, &left, &right)` gives the 8-bit images.
void runFpgaOffload(const std::vector<FpgaCase>& cases, int repeat,
                    const std::function<void(int, int, cv::Mat*, cv::Mat*)>& make_pair);

}  // namespace embedded_stereo
