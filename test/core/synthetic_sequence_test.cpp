// The frame schedule shared by the synthetic bag writer and the rostest nodes: both must
// agree on which stamp is which kind of frame.
#include "../support/synthetic_sequence.h"

#include <gtest/gtest.h>

namespace embedded_stereo {
namespace testing_support {
namespace {

TEST(SyntheticSequence, InterleavesEveryBadKindBetweenGoodFrames) {
  const SyntheticSequence seq = makeSyntheticSequence(6, 2, 8, 10.0);
  ASSERT_EQ(seq.frames.size(), 6u + 2u * 10u + 8u);
  EXPECT_EQ(seq.goodFrames(), 6 + 2 * 5 + 8);
  EXPECT_EQ(seq.lastBadFrame(), 6 + 2 * 10 - 2);
  for (size_t i = 1; i < seq.frames.size(); ++i) {
    // Never two bad frames in a row: each is followed by a good one.
    EXPECT_FALSE(seq.frames[i] != SyntheticFrameKind::kGood &&
                 seq.frames[i - 1] != SyntheticFrameKind::kGood);
  }
  EXPECT_STREQ(toString(seq.frames[6]), "mismatched_size");
}

TEST(SyntheticSequence, StampsMapBackToTheirFrames) {
  const SyntheticSequence seq = makeSyntheticSequence(3, 1, 3, 15.0);
  for (size_t i = 0; i < seq.frames.size(); ++i) {
    EXPECT_EQ(seq.frameIndex(seq.stampNanoseconds(i)), static_cast<int>(i));
    EXPECT_EQ(seq.frameIndex(seq.stampNanoseconds(i) + 20000000), -1) << "20 ms off";
  }
  EXPECT_EQ(seq.frameIndex(seq.stampNanoseconds(0) - 66666667), -1);
  EXPECT_EQ(seq.frameIndex(seq.stampNanoseconds(seq.frames.size())), -1);
  EXPECT_EQ(seq.stampNanoseconds(0), 1000LL * 1000000000LL);
}

}  // namespace
}  // namespace testing_support
}  // namespace embedded_stereo
