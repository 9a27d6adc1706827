// InputSync without a master: messages fed through PassThrough filters, as the subscribers
// would deliver them. Issue 7, fault 3: after a jump back in time the synchronisers stalled
// silently; unpaired messages vanished without a count.
#include <gtest/gtest.h>
#include <ros/time.h>
#include <sensor_msgs/CameraInfo.h>
#include <sensor_msgs/Image.h>

#include <string>
#include <vector>

#include "../../src/ros/nodelets/input_sync.h"

namespace embedded_stereo {
namespace {

using sensor_msgs::CameraInfo;
using sensor_msgs::Image;

class InputSyncTest : public ::testing::TestWithParam<bool> {  // param: approximate sync
 protected:
  void SetUp() override {
    sync_.connect(GetParam(), 5, left_, left_info_, right_, right_info_,
                  {"left/image_rect", "left/camera_info", "right/image_rect", "right/camera_info"},
                  [this](const Image::ConstPtr& l, const CameraInfo::ConstPtr& li, const Image::ConstPtr& r,
                         const CameraInfo::ConstPtr& ri) {
                    EXPECT_EQ(l->header.stamp, li->header.stamp);
                    EXPECT_EQ(r->header.stamp, ri->header.stamp);
                    sets_.push_back(l->header.stamp.toSec());
                  },
                  [this](const std::string& w) { warnings_.push_back(w); });
  }

  template <class M>
  static boost::shared_ptr<const M> message(double stamp) {
    auto m = boost::make_shared<M>();
    m->header.stamp = ros::Time(stamp);
    return m;
  }
  void left(double t) {
    left_.add(message<Image>(t));
    left_info_.add(message<CameraInfo>(t));
  }
  void right(double t, double image_offset = 0.0) {
    right_.add(message<Image>(t + image_offset));
    right_info_.add(message<CameraInfo>(t + image_offset));
  }
  void full(double t) {
    left(t);
    right(t);
  }
  bool warned(const std::string& words) const {
    for (const std::string& w : warnings_)
      if (w.find(words) != std::string::npos) return true;
    return false;
  }

  message_filters::PassThrough<Image> left_, right_;
  message_filters::PassThrough<CameraInfo> left_info_, right_info_;
  InputSync<Image, CameraInfo, Image, CameraInfo> sync_;
  std::vector<double> sets_;
  std::vector<std::string> warnings_;
};

TEST_P(InputSyncTest, PairsCompleteSets) {
  for (int i = 0; i < 10; ++i) full(1000 + i);
  EXPECT_EQ(sets_.size(), 10u);
  const SyncStatistics s = sync_.statistics();
  EXPECT_EQ(s.sets, 10);
  for (int i = 0; i < 4; ++i) {
    EXPECT_EQ(s.received[i], 10);
    EXPECT_EQ(s.unpaired[i], 0);
  }
  EXPECT_EQ(s.resets, 0);
  EXPECT_TRUE(warnings_.empty());
}

// The probe's sequence: a full frame at 1000, six left-only sets at 3000..3005, then full
// frames at 1001..1003. Every one of the last three must come out.
TEST_P(InputSyncTest, StampsJumpingBackResetTheSynchroniser) {
  full(1000);
  for (int i = 0; i < 6; ++i) left(3000 + i);
  for (int i = 1; i <= 3; ++i) full(1000 + i);
  ASSERT_EQ(sets_.size(), 4u) << "the sets after the jump back must come out";
  EXPECT_EQ(sets_[1], 1001);
  EXPECT_EQ(sets_[3], 1003);
  const SyncStatistics s = sync_.statistics();
  EXPECT_EQ(s.resets, 1);
  EXPECT_NE(s.last_reset.find("left/image_rect stamps jumped back from 3005.000 to 1001.000"),
            std::string::npos)
      << s.last_reset;
  EXPECT_EQ(s.unpaired[0], 6) << "the six left images without a right partner";
  EXPECT_EQ(s.unpaired[1], 6);
  EXPECT_EQ(s.unpaired[2], 0);
  EXPECT_TRUE(warned("input synchronisation reset")) << "a reset is warned about";
  int reset_warnings = 0;
  for (const std::string& w : warnings_) reset_warnings += w.find("reset") != std::string::npos;
  EXPECT_EQ(reset_warnings, 1) << "once";
}

// A looped bag: the same stamps again from the start.
TEST_P(InputSyncTest, ALoopedSequenceKeepsPairing) {
  for (int loop = 0; loop < 3; ++loop)
    for (int i = 0; i < 8; ++i) full(2000 + 0.1 * i);
  EXPECT_EQ(sets_.size(), 24u);
  EXPECT_EQ(sync_.statistics().resets, 2);
}

// rosbag play --loop --clock: ROS time itself goes back.
TEST_P(InputSyncTest, RosTimeGoingBackResetsTheSynchroniser) {
  ros::Time::setNow(ros::Time(500));
  full(500);
  for (int i = 0; i < 6; ++i) right(600 + i);
  ros::Time::setNow(ros::Time(100));
  full(700);  // newer stamps, so only the clock tells
  ASSERT_EQ(sets_.size(), 2u);
  const SyncStatistics s = sync_.statistics();
  EXPECT_EQ(s.resets, 1);
  EXPECT_NE(s.last_reset.find("ROS time jumped back from 500.000 to 100.000"), std::string::npos)
      << s.last_reset;
  EXPECT_EQ(s.unpaired[2], 6);
  ros::Time::setNow(ros::Time(0));
}

// Exact sync drops pairs whose stamps differ (cameras 5 ms apart): counted and warned about,
// naming the cause.
TEST_P(InputSyncTest, UnpairedMessagesAreCountedAndWarnedAbout) {
  for (int i = 0; i < 20; ++i) {
    left(4000 + 0.1 * i);
    right(4000 + 0.1 * i, GetParam() ? 0.0 : 0.005);  // approximate sync: exact pairs
  }
  const SyncStatistics s = sync_.statistics();
  if (GetParam()) {
    EXPECT_EQ(sets_.size(), 20u);
    EXPECT_EQ(s.unpaired[0], 0);
    return;
  }
  EXPECT_TRUE(sets_.empty());
  EXPECT_GE(s.unpaired[0], 15);
  EXPECT_GE(s.unpaired[2], 15);
  EXPECT_TRUE(warned("found no partner")) << (warnings_.empty() ? "" : warnings_[0]);
  EXPECT_TRUE(warned("differ by 0.005")) << (warnings_.empty() ? "" : warnings_[0]);
  EXPECT_TRUE(warned("approximate_sync true"));
  EXPECT_LE(warnings_.size(), 1u) << "throttled";
}

// A missing input leaves the others unpaired once the queue is full; the stream recovers as
// soon as the input comes back.
TEST_P(InputSyncTest, AMissingInputIsCountedAndTheStreamRecovers) {
  for (int i = 0; i < 8; ++i) left(5000 + i);
  EXPECT_TRUE(sets_.empty());
  EXPECT_GE(sync_.statistics().unpaired[0], 3);
  for (int i = 8; i < 12; ++i) full(5000 + i);
  EXPECT_EQ(sets_.size(), 4u);
  EXPECT_EQ(sync_.statistics().resets, 0);
}

// Approximate sync pairs left and right 5 ms apart; the set comes out once the next frame
// arrives (a later message could pair better until then).
class ApproximateInputSyncTest : public InputSyncTest {};

TEST_P(ApproximateInputSyncTest, PairsSkewedStampsWhenTheNextFrameArrives) {
  full(6000);
  left(6001);
  right(6001, 0.005);
  full(6002);
  full(6003);
  ASSERT_GE(sets_.size(), 3u);
  EXPECT_EQ(sets_[0], 6000);
  EXPECT_EQ(sets_[1], 6001);
  EXPECT_EQ(sets_[2], 6002);
}

INSTANTIATE_TEST_SUITE_P(Approximate, ApproximateInputSyncTest, ::testing::Values(true));

INSTANTIATE_TEST_SUITE_P(ExactAndApproximate, InputSyncTest, ::testing::Bool(),
                         [](const ::testing::TestParamInfo<bool>& info) {
                           return info.param ? "approximate" : "exact";
                         });

}  // namespace
}  // namespace embedded_stereo

int main(int argc, char** argv) {
  ros::Time::init();
  ::testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
