#include "embedded_stereo/core/matching_evidence.h"

namespace embedded_stereo {

void MatchingEvidence::create(int rows, int cols) {
  disparity.create(rows, cols, CV_16SC1);
  best_disparity.create(rows, cols, CV_16SC1);
  best_cost.create(rows, cols, CV_32SC1);
  second_disparity.create(rows, cols, CV_16SC1);
  second_cost.create(rows, cols, CV_32SC1);
  right_disparity.create(rows, cols, CV_16SC1);
}

void MatchingEvidence::setProducer(const MatcherOptions& options, const std::string& backend_name) {
  min_disparity = options.min_disparity;
  disparity_range = options.disparity_range;
  window_size = options.window_size;
  subpixel = options.subpixel != Subpixel::kOff;
  backend = backend_name;
}

void MatchingEvidence::invalidateRows(int y0, int y1) {
  const cv::Range rows(y0, y1);
  if (!small_window_disparity.empty()) small_window_disparity.rowRange(rows).setTo(kInvalidDisparity16);
  disparity.rowRange(rows).setTo(kInvalidDisparity16);
  best_disparity.rowRange(rows).setTo(kInvalidDisparity16);
  best_cost.rowRange(rows).setTo(kMaxCost);
  second_disparity.rowRange(rows).setTo(kInvalidDisparity16);
  second_cost.rowRange(rows).setTo(kMaxCost);
  right_disparity.rowRange(rows).setTo(kInvalidDisparity16);
}

void MatchingEvidence::toFloatDisparity(cv::Mat* out) const { embedded_stereo::toFloatDisparity(disparity, out); }

void toFloatDisparity(const cv::Mat& disparity, cv::Mat* out) {
  out->create(disparity.size(), CV_32FC1);
  const float scale = 1.0f / kSubpixelScale;
  for (int y = 0; y < disparity.rows; ++y) {
    const int16_t* in = disparity.ptr<int16_t>(y);
    float* o = out->ptr<float>(y);
    for (int x = 0; x < disparity.cols; ++x) {
      o[x] = in[x] == kInvalidDisparity16 ? kInvalidDisparity : in[x] * scale;
    }
  }
}

}  // namespace embedded_stereo
