#include "embedded_stereo/core/evaluation/difficulty_regions.h"

#include <cmath>
#include <vector>

#include <opencv2/imgproc.hpp>

#include "embedded_stereo/core/evaluation/evaluation_input.h"

namespace embedded_stereo {

void computeTexturelessRegion(const cv::Mat& grey, int window, double threshold, cv::Mat* region) {
  cv::Mat g;
  grey.convertTo(g, CV_32F);
  cv::Mat squared_gradient = cv::Mat::zeros(g.size(), CV_32F);
  for (int y = 0; y < g.rows; ++y) {
    const float* in = g.ptr<float>(y);
    float* out = squared_gradient.ptr<float>(y);
    for (int x = 0; x + 1 < g.cols; ++x) {
      const float d = in[x + 1] - in[x];
      out[x] = d * d;
    }
    if (g.cols > 1) out[g.cols - 1] = out[g.cols - 2];  // replicate the last difference
  }
  cv::Mat mean;
  cv::blur(squared_gradient, mean, cv::Size(window, window), cv::Point(-1, -1),
           cv::BORDER_REPLICATE);
  *region = mean < threshold;
}

void computeDiscontinuityRegion(const cv::Mat& ground_truth, double gap, int box, cv::Mat* region) {
  cv::Mat jumps = cv::Mat::zeros(ground_truth.size(), CV_8UC1);
  for (int y = 0; y < ground_truth.rows; ++y) {
    const float* g = ground_truth.ptr<float>(y);
    const float* below = y + 1 < ground_truth.rows ? ground_truth.ptr<float>(y + 1) : nullptr;
    uchar* j = jumps.ptr<uchar>(y);
    uchar* j_below = below != nullptr ? jumps.ptr<uchar>(y + 1) : nullptr;
    for (int x = 0; x < ground_truth.cols; ++x) {
      if (!isKnownGroundTruth(g[x])) continue;
      if (x + 1 < ground_truth.cols && isKnownGroundTruth(g[x + 1]) &&
          std::abs(g[x + 1] - g[x]) > gap) {
        j[x] = j[x + 1] = 255;
      }
      if (below != nullptr && isKnownGroundTruth(below[x]) && std::abs(below[x] - g[x]) > gap) {
        j[x] = j_below[x] = 255;
      }
    }
  }
  cv::dilate(jumps, *region, cv::Mat::ones(box, box, CV_8UC1));
  cv::bitwise_and(*region, knownGroundTruthMask(ground_truth), *region);
}

void computeOccludedRegion(const cv::Mat& ground_truth, const cv::Mat& right_ground_truth,
                           double tolerance, cv::Mat* region) {
  *region = cv::Mat::zeros(ground_truth.size(), CV_8UC1);
  const bool have_right = !right_ground_truth.empty() &&
                          right_ground_truth.size() == ground_truth.size() &&
                          right_ground_truth.type() == CV_32FC1;
  const int cols = ground_truth.cols;
  std::vector<float> nearest(cols);
  for (int y = 0; y < ground_truth.rows; ++y) {
    const float* g = ground_truth.ptr<float>(y);
    uchar* occ = region->ptr<uchar>(y);
    // Largest disparity seen at each right column (a z-buffer of the right view).
    std::fill(nearest.begin(), nearest.end(), -1.0f);
    for (int x = 0; x < cols; ++x) {
      if (!isKnownGroundTruth(g[x])) continue;
      const int xr = static_cast<int>(std::lround(x - g[x]));
      if (xr >= 0 && xr < cols) nearest[xr] = std::max(nearest[xr], g[x]);
    }
    const float* gr = have_right ? right_ground_truth.ptr<float>(y) : nullptr;
    for (int x = 0; x < cols; ++x) {
      if (!isKnownGroundTruth(g[x])) continue;
      const int xr = static_cast<int>(std::lround(x - g[x]));
      bool occluded = xr < 0 || xr >= cols;
      if (!occluded && gr != nullptr && isKnownGroundTruth(gr[xr])) {
        occluded = std::abs(gr[xr] - g[x]) > tolerance;
      } else if (!occluded) {
        occluded = nearest[xr] > g[x] + tolerance;
      }
      if (occluded) occ[x] = 255;
    }
  }
}

DifficultyRegions makeDifficultyRegions(const cv::Mat& left_grey, const cv::Mat& ground_truth,
                                        const cv::Mat& right_ground_truth, const cv::Mat& nonocc,
                                        const cv::Mat& all, const cv::Mat& disc,
                                        const cv::Mat& textureless) {
  DifficultyRegions r;
  const cv::Mat known = knownGroundTruthMask(ground_truth);
  if (!disc.empty()) {
    r.discontinuities = disc == 255;
    r.discontinuities_source = "disc.png (255)";
  } else {
    computeDiscontinuityRegion(ground_truth, 2.0, 9, &r.discontinuities);
    r.discontinuities_source = "computed (gt jump > 2 px, 9x9 dilation)";
  }
  if (!all.empty() && !nonocc.empty()) {
    r.occluded = (all == 255) & (nonocc != 255);
    r.occluded_source = "all.png - nonocc.png";
  } else {
    computeOccludedRegion(ground_truth, right_ground_truth, 1.0, &r.occluded);
    r.occluded_source = right_ground_truth.empty() ? "computed (left gt visibility)"
                                                   : "computed (left-right gt check)";
  }
  if (!textureless.empty()) {
    r.textureless = textureless == 255;
    r.textureless_source = "textureless mask";
  } else {
    computeTexturelessRegion(left_grey, 3, 4.0, &r.textureless);
    r.textureless_source = "computed (3x3 mean squared x-gradient < 4)";
  }
  r.discontinuities &= known;
  r.textureless &= known;
  r.occluded &= known;
  r.combined = r.discontinuities | r.textureless | r.occluded;
  return r;
}

}  // namespace embedded_stereo
