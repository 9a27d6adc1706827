// Exact or approximate time synchronisation of a nodelet's four inputs, chosen by its
// `approximate_sync` parameter (the disparity and point_cloud nodelets).
#pragma once

#include <memory>

#include <message_filters/sync_policies/approximate_time.h>
#include <message_filters/sync_policies/exact_time.h>
#include <message_filters/synchronizer.h>

namespace embedded_stereo {

template <typename M0, typename M1, typename M2, typename M3>
class InputSync {
 public:
  // Connects the four filters (subscribers) with a queue of `queue_size` sets and calls
  // `callback` with each synchronised set. Call once.
  template <typename F0, typename F1, typename F2, typename F3, typename Callback>
  void connect(bool approximate, int queue_size, F0& f0, F1& f1, F2& f2, F3& f3,
               const Callback& callback) {
    if (approximate) {
      approximate_.reset(new message_filters::Synchronizer<Approximate>(Approximate(queue_size), f0, f1, f2, f3));
      approximate_->registerCallback(callback);
    } else {
      exact_.reset(new message_filters::Synchronizer<Exact>(Exact(queue_size), f0, f1, f2, f3));
      exact_->registerCallback(callback);
    }
  }

 private:
  using Exact = message_filters::sync_policies::ExactTime<M0, M1, M2, M3>;
  using Approximate = message_filters::sync_policies::ApproximateTime<M0, M1, M2, M3>;
  std::unique_ptr<message_filters::Synchronizer<Exact>> exact_;
  std::unique_ptr<message_filters::Synchronizer<Approximate>> approximate_;
};

}  // namespace embedded_stereo
