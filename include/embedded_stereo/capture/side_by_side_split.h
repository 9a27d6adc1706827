// The split of a side-by-side frame (left view | right view, as common USB stereo cameras and
// side-by-side videos deliver) into its two views, without copying.
#pragma once

#include <opencv2/core.hpp>

#include "embedded_stereo/core/status.h"

namespace embedded_stereo {

// `left` and `right` become views (ROIs) of the left and right halves of `frame`, sharing its
// buffer. An error for an empty frame or an odd width.
Status splitSideBySide(const cv::Mat& frame, cv::Mat* left, cv::Mat* right);

}  // namespace embedded_stereo
