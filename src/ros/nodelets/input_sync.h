// Exact or approximate time synchronisation of a nodelet's four inputs (the disparity and
// point_cloud nodelets), chosen by its `approximate_sync` parameter, around message_filters'
// synchronisers, with what they lack:
//  - a jump back in time resets them. message_filters keeps the newest incomplete sets: after
//    stamps jump back (a looped bag, a restarted camera driver) every older set is evicted as
//    soon as it arrives and nothing is ever output again (issue 7, fault 3). A jump is an
//    input whose stamp is older than its previous one, or ROS time going backwards (rosbag
//    play --loop --clock);
//  - messages that find no partner are counted per input (SyncStatistics) and reported
//    through `warn`, throttled, instead of vanishing: with exact sync, left and right stamps
//    5 ms apart never pair.
// Threading: every input callback and the set callback run under one mutex (the nodelets
// subscribe on their single-threaded queue anyway); statistics() may be called from any
// thread.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <deque>
#include <functional>
#include <memory>
#include <mutex>
#include <sstream>
#include <string>

#include <boost/bind/bind.hpp>
#include <message_filters/pass_through.h>
#include <message_filters/sync_policies/approximate_time.h>
#include <message_filters/sync_policies/exact_time.h>
#include <message_filters/synchronizer.h>
#include <ros/ros.h>

#include "sync_statistics.h"

namespace embedded_stereo {

template <typename M0, typename M1, typename M2, typename M3>
class InputSync {
 public:
  using SetCallback = std::function<void(const boost::shared_ptr<const M0>&, const boost::shared_ptr<const M1>&,
                                         const boost::shared_ptr<const M2>&, const boost::shared_ptr<const M3>&)>;
  // Receives each warning once (a reset) or at most every few seconds (unpaired inputs).
  using WarnCallback = std::function<void(const std::string&)>;

  InputSync() = default;
  InputSync(const InputSync&) = delete;
  InputSync& operator=(const InputSync&) = delete;
  ~InputSync() {
    for (message_filters::Connection& c : connections_) c.disconnect();
    std::lock_guard<std::recursive_mutex> lock(mutex_);
    exact_.reset();
    approximate_.reset();
  }

  // Connects the four filters (subscribers) with a queue of `queue_size` sets; `inputs` name
  // them in statistics and warnings. `on_set` is called with each synchronised set. Call once.
  template <typename F0, typename F1, typename F2, typename F3>
  void connect(bool approximate, int queue_size, F0& f0, F1& f1, F2& f2, F3& f3,
               const std::array<std::string, 4>& inputs, SetCallback on_set, WarnCallback warn) {
    std::lock_guard<std::recursive_mutex> lock(mutex_);
    approximate_sync_ = approximate;
    queue_size_ = std::max(1, queue_size);
    on_set_ = std::move(on_set);
    warn_ = std::move(warn);
    {
      std::lock_guard<std::mutex> stats_lock(stats_mutex_);
      stats_.inputs = inputs;
    }
    connections_[0] = f0.registerCallback(boost::function<void(const ros::MessageEvent<M0 const>&)>(
        [this](const ros::MessageEvent<M0 const>& e) { input<0>(e, &pass0_); }));
    connections_[1] = f1.registerCallback(boost::function<void(const ros::MessageEvent<M1 const>&)>(
        [this](const ros::MessageEvent<M1 const>& e) { input<1>(e, &pass1_); }));
    connections_[2] = f2.registerCallback(boost::function<void(const ros::MessageEvent<M2 const>&)>(
        [this](const ros::MessageEvent<M2 const>& e) { input<2>(e, &pass2_); }));
    connections_[3] = f3.registerCallback(boost::function<void(const ros::MessageEvent<M3 const>&)>(
        [this](const ros::MessageEvent<M3 const>& e) { input<3>(e, &pass3_); }));
    makeSynchronizer();
  }

  SyncStatistics statistics() const {
    std::lock_guard<std::mutex> lock(stats_mutex_);
    return stats_;
  }

 private:
  using Exact = message_filters::sync_policies::ExactTime<M0, M1, M2, M3>;
  using Approximate = message_filters::sync_policies::ApproximateTime<M0, M1, M2, M3>;

  void makeSynchronizer() {
    using namespace boost::placeholders;
    exact_.reset();
    approximate_.reset();
    if (approximate_sync_) {
      approximate_.reset(new message_filters::Synchronizer<Approximate>(Approximate(queue_size_), pass0_,
                                                                          pass1_, pass2_, pass3_));
      approximate_->registerCallback(boost::bind(&InputSync::set, this, _1, _2, _3, _4));
    } else {
      exact_.reset(new message_filters::Synchronizer<Exact>(Exact(queue_size_), pass0_, pass1_, pass2_, pass3_));
      exact_->registerCallback(boost::bind(&InputSync::set, this, _1, _2, _3, _4));
    }
  }

  template <int i, typename M>
  void input(const ros::MessageEvent<M const>& event, message_filters::PassThrough<M>* pass) {
    std::lock_guard<std::recursive_mutex> lock(mutex_);
    const ros::Time stamp = event.getMessage()->header.stamp;
    const ros::Time now = ros::Time::now();
    if (now < last_now_) {
      reset("ROS time jumped back from " + seconds(last_now_) + " to " + seconds(now) +
            " s (rosbag play --loop --clock?)");
    }
    last_now_ = now;
    if (stamp < last_stamp_[i]) {
      reset(name(i) + " stamps jumped back from " + seconds(last_stamp_[i]) + " to " +
            seconds(stamp) + " s (a looped bag or a restarted driver?)");
    }
    last_stamp_[i] = stamp;
    waiting_[i].push_back(stamp);
    {
      std::lock_guard<std::mutex> stats_lock(stats_mutex_);
      ++stats_.received[i];
    }
    // The synchroniser holds at most queue_size messages of an input: it dropped the oldest.
    if (static_cast<int>(waiting_[i].size()) > queue_size_) {
      const ros::Time dropped = waiting_[i].front();
      unpaired(i, dropped);
      waiting_[i].pop_front();
      warnUnpaired(i, dropped);
    }
    pass->add(event);
  }

  void set(const boost::shared_ptr<const M0>& m0, const boost::shared_ptr<const M1>& m1,
           const boost::shared_ptr<const M2>& m2, const boost::shared_ptr<const M3>& m3) {
    const std::array<ros::Time, 4> stamps{m0->header.stamp, m1->header.stamp, m2->header.stamp,
                                          m3->header.stamp};
    int dropped_input = -1;
    ros::Time dropped;
    for (int i = 0; i < 4; ++i) {
      // Older messages can never be paired any more: the synchroniser discarded them.
      while (!waiting_[i].empty() && waiting_[i].front() < stamps[i]) {
        dropped = waiting_[i].front();
        dropped_input = i;
        unpaired(i, dropped);
        waiting_[i].pop_front();
      }
      if (!waiting_[i].empty() && waiting_[i].front() == stamps[i]) waiting_[i].pop_front();
    }
    {
      std::lock_guard<std::mutex> stats_lock(stats_mutex_);
      ++stats_.sets;
    }
    if (dropped_input >= 0) warnUnpaired(dropped_input, dropped);
    if (on_set_) on_set_(m0, m1, m2, m3);
  }

  // Discards every waiting message (counted as unpaired) and starts a fresh synchroniser.
  void reset(const std::string& reason) {
    long discarded = 0;
    for (int i = 0; i < 4; ++i) {
      for (const ros::Time& t : waiting_[i]) unpaired(i, t);
      discarded += static_cast<long>(waiting_[i].size());
      waiting_[i].clear();
      last_stamp_[i] = ros::Time();
    }
    makeSynchronizer();
    {
      std::lock_guard<std::mutex> stats_lock(stats_mutex_);
      ++stats_.resets;
      stats_.last_reset = reason;
    }
    if (warn_) {
      warn_(reason + ": input synchronisation reset, " + std::to_string(discarded) +
            " waiting message(s) discarded");
    }
  }

  void unpaired(int i, const ros::Time& stamp) {
    last_unpaired_[i] = stamp;
    std::lock_guard<std::mutex> stats_lock(stats_mutex_);
    ++stats_.unpaired[i];
  }

  // At most one warning every 5 s (wall clock), with the counts and, if the message of input
  // `i` stamped `stamp` just dropped had a near but not equal stamp on another input, the
  // likely cause.
  void warnUnpaired(int i, const ros::Time& stamp) {
    const ros::WallTime now = ros::WallTime::now();
    if (!warn_ || (!last_warning_.isZero() && (now - last_warning_).toSec() < 5.0)) return;
    last_warning_ = now;
    const SyncStatistics s = statistics();
    std::ostringstream text;
    text << "input messages that found no partner (no output for them): ";
    for (int j = 0; j < 4; ++j) text << (j ? ", " : "") << s.inputs[j] << " " << s.unpaired[j];
    double closest = 0.0;
    auto consider = [&](const ros::Time& other) {
      if (other.isZero()) return;
      const double gap = std::fabs((other - stamp).toSec());
      if (gap > 0.0 && gap < 1.0 && (closest == 0.0 || gap < closest)) closest = gap;
    };
    for (int j = 0; j < 4; ++j) {
      if (j == i) continue;
      consider(last_unpaired_[j]);
      for (const ros::Time& t : waiting_[j]) consider(t);
    }
    if (closest > 0.0 && !approximate_sync_) {
      text << "; stamps of different inputs differ by " << closest
           << " s: exact sync pairs only equal stamps (set approximate_sync true if the "
              "cameras are not triggered together)";
    } else {
      text << "; an input is missing, late or slower than the others (queue_size "
           << queue_size_ << ")";
    }
    warn_(text.str());
  }

  std::string name(int i) const {
    std::lock_guard<std::mutex> stats_lock(stats_mutex_);
    return stats_.inputs[i];
  }

  static std::string seconds(const ros::Time& t) {
    std::ostringstream s;
    s.setf(std::ios::fixed);
    s.precision(3);
    s << t.toSec();
    return s.str();
  }

  std::recursive_mutex mutex_;  // guards everything below but the statistics
  bool approximate_sync_ = false;
  int queue_size_ = 5;
  SetCallback on_set_;
  WarnCallback warn_;
  message_filters::PassThrough<M0> pass0_;
  message_filters::PassThrough<M1> pass1_;
  message_filters::PassThrough<M2> pass2_;
  message_filters::PassThrough<M3> pass3_;
  std::unique_ptr<message_filters::Synchronizer<Exact>> exact_;
  std::unique_ptr<message_filters::Synchronizer<Approximate>> approximate_;
  std::array<message_filters::Connection, 4> connections_;  // to the four input filters
  std::array<std::deque<ros::Time>, 4> waiting_;  // stamps received, not yet in a set
  std::array<ros::Time, 4> last_stamp_;           // newest stamp per input
  std::array<ros::Time, 4> last_unpaired_;
  ros::Time last_now_;
  ros::WallTime last_warning_;

  mutable std::mutex stats_mutex_;
  SyncStatistics stats_;
};

}  // namespace embedded_stereo
