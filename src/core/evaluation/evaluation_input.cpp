#include "embedded_stereo/core/evaluation/evaluation_input.h"

#include <string>

namespace embedded_stereo {
namespace {

std::string describe(const cv::Mat& m) {
  return std::to_string(m.cols) + "x" + std::to_string(m.rows) + " " + cv::typeToString(m.type());
}

}  // namespace

Status checkEvaluationInput(const cv::Mat& disparity, const cv::Mat& ground_truth,
                            const cv::Mat& mask) {
  if (disparity.empty() || disparity.type() != CV_32FC1) {
    return Status::Error("disparity must be a non-empty CV_32FC1 image in pixels, got " +
                         describe(disparity));
  }
  if (ground_truth.type() != CV_32FC1 || ground_truth.size() != disparity.size()) {
    return Status::Error("ground truth must be CV_32FC1 of the disparity's size (" +
                         describe(disparity) + "), got " + describe(ground_truth));
  }
  if (!mask.empty() && (mask.type() != CV_8UC1 || mask.size() != disparity.size())) {
    return Status::Error("mask must be empty or CV_8UC1 of the disparity's size, got " +
                         describe(mask));
  }
  return Status::Ok();
}

cv::Mat knownGroundTruthMask(const cv::Mat& ground_truth) {
  cv::Mat mask(ground_truth.size(), CV_8UC1);
  for (int y = 0; y < ground_truth.rows; ++y) {
    const float* g = ground_truth.ptr<float>(y);
    uchar* m = mask.ptr<uchar>(y);
    for (int x = 0; x < ground_truth.cols; ++x) m[x] = isKnownGroundTruth(g[x]) ? 255 : 0;
  }
  return mask;
}

}  // namespace embedded_stereo
