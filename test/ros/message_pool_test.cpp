// MessagePool: a message comes back only when nobody else holds it; at most `capacity` are
// kept; a reused message keeps its buffer. (held_messages.test checks the nodelets with it.)
#include "embedded_stereo/ros/message_pool.h"

#include <boost/weak_ptr.hpp>
#include <gtest/gtest.h>
#include <sensor_msgs/Image.h>

#include <vector>

namespace embedded_stereo {
namespace {

using Pool = MessagePool<sensor_msgs::Image>;
using ImagePtr = boost::shared_ptr<sensor_msgs::Image>;

TEST(MessagePool, GivesAMessageBackOnlyWhenNobodyHoldsIt) {
  Pool pool(4);
  ImagePtr first = pool.take();
  const sensor_msgs::Image* first_address = first.get();
  sensor_msgs::ImageConstPtr held = first;  // a subscriber holds it
  first.reset();
  ImagePtr second = pool.take();
  EXPECT_NE(second.get(), held.get());
  const sensor_msgs::Image* second_address = second.get();
  second.reset();  // published and let go by everyone
  EXPECT_EQ(pool.take().get(), second_address);
  held.reset();
  // Both are free now; either may come back, never a third.
  const sensor_msgs::Image* again = pool.take().get();
  EXPECT_EQ(pool.size(), 2u);
  EXPECT_TRUE(again == first_address || again == second_address) << "a new message while two were free";
}

TEST(MessagePool, KeepsAtMostItsCapacityAndTheLatest) {
  Pool pool(2);
  std::vector<ImagePtr> held{pool.take(), pool.take(), pool.take()};
  EXPECT_EQ(pool.size(), 2u);
  EXPECT_NE(held[0].get(), held[1].get());
  EXPECT_NE(held[1].get(), held[2].get());
  // The third took the place of the first: the first is no longer kept, the third is.
  boost::weak_ptr<sensor_msgs::Image> first = held[0];
  const sensor_msgs::Image* third = held[2].get();
  held[0].reset();
  EXPECT_TRUE(first.expired()) << "the message replaced in the pool was still kept";
  held[2].reset();
  EXPECT_EQ(pool.take().get(), third) << "the latest message was not kept for reuse";
  EXPECT_EQ(pool.size(), 2u);
}

TEST(MessagePool, AReusedMessageKeepsItsBuffer) {
  Pool pool(1);
  const uint8_t* buffer = nullptr;
  {
    ImagePtr m = pool.take();
    m->data.resize(640 * 480);
    m->data[1234] = 77;
    buffer = m->data.data();
  }
  ImagePtr m = pool.take();
  m->data.resize(640 * 480);  // the same size: no allocation, nothing cleared
  EXPECT_EQ(m->data.data(), buffer);
  EXPECT_EQ(m->data[1234], 77);
}

}  // namespace
}  // namespace embedded_stereo
