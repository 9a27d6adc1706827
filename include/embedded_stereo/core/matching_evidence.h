// Per-pixel evidence of one matching pass: what a backend (CPU or FPGA) hands to the
// confidence filter. All planes have the size of the left image.
#pragma once

#include <string>

#include <opencv2/core.hpp>

#include "embedded_stereo/core/disparity.h"
#include "embedded_stereo/core/matcher_options.h"

namespace embedded_stereo {

// Optional evidence planes a consumer asks a backend for.
struct EvidenceRequest {
  bool small_window = false;  // small_window_disparity (window_size - 2; needs window >= 5)
  bool texture = false;       // texture
};

struct MatchingEvidence {
  // Winner-take-all disparity, fixed point (value / kSubpixelScale = pixels), subpixel-refined
  // when the matcher's subpixel option is on. CV_16SC1, kInvalidDisparity16 where invalid.
  cv::Mat disparity;
  // Integer disparity of the minimum SAD (ties: the smallest disparity wins). CV_16SC1.
  cv::Mat best_disparity;
  // SAD of the best match, grey levels summed over the window. CV_32SC1, kMaxCost if invalid.
  cv::Mat best_cost;
  // Disparity and SAD of the best match outside best_disparity +-1. CV_16SC1 / CV_32SC1;
  // kInvalidDisparity16 / kMaxCost where no such candidate exists.
  cv::Mat second_disparity;
  cv::Mat second_cost;
  // Right-referenced best disparity: at right-image column x_r, the disparity d whose left
  // pixel x_r + d matches it best (same costs, ties: smallest d). CV_16SC1, indexed by x_r.
  cv::Mat right_disparity;

  // Optional planes, empty unless the matcher was asked for them (later confidence methods).
  // Integer disparity found with a window 2 smaller (multi-window distance): the minimum of
  // the smaller window's SAD over the same pixels and candidate disparities as the main
  // window (ties: smallest d), computed in the same pass. CV_16SC1.
  cv::Mat small_window_disparity;
  // Variance of the left grey levels (before any prefilter) over the window, grey levels^2,
  // so texture thresholds mean the same for every backend. CV_32FC1; NaN where the window
  // leaves the image.
  cv::Mat texture;

  // What produced it.
  int min_disparity = 0;
  int disparity_range = 0;
  int window_size = 0;
  bool subpixel = false;
  std::string backend;

  // Allocates every mandatory plane for a rows x cols image (no-op if already that size).
  void create(int rows, int cols);
  // Records what produced it: the options' disparity range, window and subpixel mode, and the
  // backend's name.
  void setProducer(const MatcherOptions& options, const std::string& backend_name);
  // Marks rows [y0, y1) of every plane present as "no candidate" (invalid disparities,
  // kMaxCost); the optional planes only when allocated.
  void invalidateRows(int y0, int y1);
  cv::Size size() const { return best_disparity.size(); }
  // Float disparity in pixels (NaN invalid) from the fixed-point plane.
  void toFloatDisparity(cv::Mat* out) const;
};

// A fixed-point disparity (CV_16SC1, 1/kSubpixelScale pixel, kInvalidDisparity16 invalid) as
// CV_32FC1 pixels, NaN invalid.
void toFloatDisparity(const cv::Mat& disparity, cv::Mat* out);

}  // namespace embedded_stereo
