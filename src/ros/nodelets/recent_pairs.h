// The raw pairs the rectify nodelet keeps for self-calibration of its affine correction: at
// most `capacity` grey pairs, one per `interval` seconds of stamps, left and right matched by
// stamp (within `tolerance` seconds). Copies are taken only when a pair is due, so keeping
// them costs a copy per interval, not per frame.
#pragma once

#include <cmath>
#include <deque>
#include <mutex>
#include <vector>

#include <opencv2/core.hpp>
#include <ros/time.h>

#include "embedded_stereo/core/rectification/affine_estimation.h"

namespace embedded_stereo {

class RecentPairs {
 public:
  void configure(int capacity, double interval, double tolerance = 0.005) {
    std::lock_guard<std::mutex> lock(mutex_);
    capacity_ = capacity;
    interval_ = interval;
    tolerance_ = tolerance;
    pairs_.clear();
  }

  // Whether a view with this stamp would be kept (a pair is due, or this completes one).
  bool wants(const ros::Time& stamp) {
    std::lock_guard<std::mutex> lock(mutex_);
    return capacity_ > 0 && (matchesPending(stamp) || due(stamp));
  }

  // Offers one grey view (copied if wanted).
  void offer(bool left, const ros::Time& stamp, const cv::Mat& grey) {
    std::lock_guard<std::mutex> lock(mutex_);
    if (capacity_ <= 0) return;
    if (matchesPending(stamp) && left != pending_left_) {
      AffineEstimationPair pair;
      (left ? pair.left : pair.right) = grey.clone();
      (left ? pair.right : pair.left) = pending_;
      pairs_.push_back(pair);
      while (static_cast<int>(pairs_.size()) > capacity_) pairs_.pop_front();
      last_kept_ = stamp;
      pending_stamp_ = ros::Time();
      pending_.release();
      return;
    }
    if (!due(stamp)) return;
    pending_left_ = left;
    pending_stamp_ = stamp;
    grey.copyTo(pending_);
  }

  std::vector<AffineEstimationPair> pairs() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return std::vector<AffineEstimationPair>(pairs_.begin(), pairs_.end());
  }

 private:
  // (mutex_ held) The stamp completes the waiting view's pair.
  bool matchesPending(const ros::Time& stamp) const {
    return !pending_stamp_.isZero() && std::abs((stamp - pending_stamp_).toSec()) <= tolerance_;
  }
  // (mutex_ held) A new pair is due: none kept yet, stamps went back, or an interval passed.
  bool due(const ros::Time& stamp) const {
    return last_kept_.isZero() || stamp < last_kept_ || (stamp - last_kept_).toSec() >= interval_;
  }

  mutable std::mutex mutex_;
  int capacity_ = 0;
  double interval_ = 1.0, tolerance_ = 0.005;
  std::deque<AffineEstimationPair> pairs_;
  ros::Time last_kept_, pending_stamp_;
  bool pending_left_ = true;
  cv::Mat pending_;
};

}  // namespace embedded_stereo
