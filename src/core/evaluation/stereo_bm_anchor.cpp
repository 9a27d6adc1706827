#include "embedded_stereo/core/evaluation/stereo_bm_anchor.h"

#include "embedded_stereo/core/evaluation/opencv_disparity.h"

#include <limits>
#include <sstream>
#include <string>

namespace embedded_stereo {
namespace {

bool isOddIn(int v, int lo, int hi) { return v % 2 == 1 && v >= lo && v <= hi; }

std::string checkOptions(const StereoBmOptions& o) {
  std::ostringstream why;
  if (!isOddIn(o.prefilter_size, 5, 255)) {
    why << "prefilter_size " << o.prefilter_size << " must be odd, 5..255";
  } else if (o.prefilter_cap < 1 || o.prefilter_cap > 63) {
    why << "prefilter_cap " << o.prefilter_cap << " must be 1..63";
  } else if (!isOddIn(o.correlation_window_size, 5, 255)) {
    why << "correlation_window_size " << o.correlation_window_size << " must be odd, 5..255";
  } else if (o.disparity_range <= 0 || o.disparity_range % 16 != 0) {
    why << "disparity_range " << o.disparity_range << " must be a positive multiple of 16";
  } else if (o.uniqueness_ratio < 0 || o.texture_threshold < 0 || o.speckle_size < 0 ||
             o.speckle_range < 0) {
    why << "uniqueness_ratio, texture_threshold, speckle_size and speckle_range must be >= 0";
  } else if (o.prefilter_type != cv::StereoBM::PREFILTER_XSOBEL &&
             o.prefilter_type != cv::StereoBM::PREFILTER_NORMALIZED_RESPONSE) {
    why << "prefilter_type " << o.prefilter_type << " is neither XSOBEL nor NORMALIZED_RESPONSE";
  }
  return why.str();
}

}  // namespace

StereoBmAnchor::StereoBmAnchor() : matcher_(cv::StereoBM::create()) { setOptions(options_); }

Status StereoBmAnchor::setOptions(const StereoBmOptions& o) {
  const std::string why = checkOptions(o);
  if (!why.empty()) return Status::Error("StereoBM: " + why);
  options_ = o;
  matcher_->setPreFilterType(o.prefilter_type);
  matcher_->setPreFilterSize(o.prefilter_size);
  matcher_->setPreFilterCap(o.prefilter_cap);
  matcher_->setBlockSize(o.correlation_window_size);
  matcher_->setMinDisparity(o.min_disparity);
  matcher_->setNumDisparities(o.disparity_range);
  matcher_->setUniquenessRatio(o.uniqueness_ratio);
  matcher_->setTextureThreshold(o.texture_threshold);
  matcher_->setSpeckleWindowSize(o.speckle_size);
  matcher_->setSpeckleRange(o.speckle_range);
  matcher_->setDisp12MaxDiff(o.disp12_max_diff);
  return Status::Ok();
}

Status StereoBmAnchor::compute(const cv::Mat& left_grey, const cv::Mat& right_grey,
                               cv::Mat* disparity) {
  if (disparity == nullptr) return Status::Error("StereoBM: disparity must not be null");
  if (left_grey.type() != CV_8UC1 || right_grey.type() != CV_8UC1) {
    return Status::Error("StereoBM needs CV_8UC1 images");
  }
  if (left_grey.size() != right_grey.size()) {
    return Status::Error("StereoBM: left and right images differ in size");
  }
  const int window = options_.correlation_window_size;
  if (left_grey.cols < window || left_grey.rows < window) {
    return Status::Error("StereoBM: image smaller than the correlation window");
  }
  return computeOpenCvDisparity(*matcher_, "StereoBM", left_grey, right_grey, options_.min_disparity,
                                &fixed_point_, disparity);
}

}  // namespace embedded_stereo
