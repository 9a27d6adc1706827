#include "embedded_stereo/core/evaluation/opencv_disparity.h"

#include <limits>
#include <string>

namespace embedded_stereo {

Status computeOpenCvDisparity(cv::StereoMatcher& matcher, const char* name, const cv::Mat& left,
                              const cv::Mat& right, int min_disparity, cv::Mat* fixed_point,
                              cv::Mat* disparity) {
  try {
    matcher.compute(left, right, *fixed_point);
  } catch (const cv::Exception& e) {
    return Status::Error(std::string(name) + " failed: " + e.what());
  }
  disparity->create(fixed_point->size(), CV_32FC1);
  const int invalid_below = min_disparity * 16;
  for (int y = 0; y < fixed_point->rows; ++y) {
    const int16_t* in = fixed_point->ptr<int16_t>(y);
    float* out = disparity->ptr<float>(y);
    for (int x = 0; x < fixed_point->cols; ++x) {
      out[x] = in[x] < invalid_below ? std::numeric_limits<float>::quiet_NaN() : in[x] / 16.0f;
    }
  }
  return Status::Ok();
}

}  // namespace embedded_stereo
