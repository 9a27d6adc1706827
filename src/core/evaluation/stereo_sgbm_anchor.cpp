#include "embedded_stereo/core/evaluation/stereo_sgbm_anchor.h"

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
  try {
    matcher_->compute(left_grey, right_grey, fixed_point_);
  } catch (const cv::Exception& e) {
    return Status::Error(std::string("StereoSGBM failed: ") + e.what());
  }
  disparity->create(fixed_point_.size(), CV_32FC1);
  const int invalid_below = options_.min_disparity * 16;
  for (int y = 0; y < fixed_point_.rows; ++y) {
    const int16_t* in = fixed_point_.ptr<int16_t>(y);
    float* out = disparity->ptr<float>(y);
    for (int x = 0; x < fixed_point_.cols; ++x) {
      out[x] = in[x] < invalid_below ? std::numeric_limits<float>::quiet_NaN() : in[x] / 16.0f;
    }
  }
  return Status::Ok();
}

}  // namespace embedded_stereo
