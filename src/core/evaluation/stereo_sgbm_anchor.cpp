#include "embedded_stereo/core/evaluation/stereo_sgbm_anchor.h"

#include "embedded_stereo/core/evaluation/opencv_disparity.h"

#include <limits>
#include <string>

namespace embedded_stereo {

StereoSgbmAnchor::StereoSgbmAnchor() : matcher_(cv::StereoSGBM::create()) { setOptions(options_); }

Status StereoSgbmAnchor::setOptions(const StereoSgbmOptions& o) {
  if (o.disparity_range <= 0 || o.disparity_range % 16 != 0) {
    return Status::Error("StereoSGBM: disparity_range must be a positive multiple of 16");
  }
  if (o.block_size < 1 || o.block_size > 11 || o.block_size % 2 == 0) {
    return Status::Error("StereoSGBM: block_size must be odd, 1..11");
  }
  if (o.p1 < 0 || o.p2 <= o.p1) return Status::Error("StereoSGBM: need 0 <= p1 < p2");
  if (o.uniqueness_ratio < 0 || o.speckle_window_size < 0 || o.speckle_range < 0) {
    return Status::Error("StereoSGBM: uniqueness_ratio and speckle parameters must be >= 0");
  }
  options_ = o;
  matcher_->setMinDisparity(o.min_disparity);
  matcher_->setNumDisparities(o.disparity_range);
  matcher_->setBlockSize(o.block_size);
  matcher_->setP1(o.p1);
  matcher_->setP2(o.p2);
  matcher_->setUniquenessRatio(o.uniqueness_ratio);
  matcher_->setSpeckleWindowSize(o.speckle_window_size);
  matcher_->setSpeckleRange(o.speckle_range);
  matcher_->setDisp12MaxDiff(o.disp12_max_diff);
  matcher_->setPreFilterCap(o.prefilter_cap);
  matcher_->setMode(o.mode);
  return Status::Ok();
}

Status StereoSgbmAnchor::compute(const cv::Mat& left_grey, const cv::Mat& right_grey,
                                 cv::Mat* disparity) {
  if (disparity == nullptr) return Status::Error("StereoSGBM: disparity must not be null");
  if (left_grey.empty() || left_grey.depth() != CV_8U || left_grey.type() != right_grey.type() ||
      left_grey.size() != right_grey.size()) {
    return Status::Error("StereoSGBM needs two 8-bit images of the same size and type");
  }
  return computeOpenCvDisparity(*matcher_, "StereoSGBM", left_grey, right_grey, options_.min_disparity,
                                &fixed_point_, disparity);
}

}  // namespace embedded_stereo
