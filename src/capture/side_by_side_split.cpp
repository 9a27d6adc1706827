#include "embedded_stereo/capture/side_by_side_split.h"

#include <string>

namespace embedded_stereo {

Status splitSideBySide(const cv::Mat& frame, cv::Mat* left, cv::Mat* right) {
  if (frame.empty() || frame.dims != 2) return Status::Error("side-by-side frame is empty");
  if (frame.cols % 2 != 0) {
    return Status::Error("side-by-side frame of odd width " + std::to_string(frame.cols) +
                         ": the two views must have the same width");
  }
  const int half = frame.cols / 2;
  *left = frame(cv::Rect(0, 0, half, frame.rows));
  *right = frame(cv::Rect(half, 0, half, frame.rows));
  return Status::Ok();
}

}  // namespace embedded_stereo
