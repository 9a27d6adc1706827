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

void MatchingEvidence::toFloatDisparity(cv::Mat* out) const {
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
