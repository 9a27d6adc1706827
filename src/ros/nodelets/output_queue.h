// Publisher queue of the outputs users subscribe to from other processes (disparity, points2):
// the frames a subscriber may fall behind by over TCP before the oldest is dropped. A 640x480
// cloud is 4.9 MB; at 30 Hz a subscriber that reads it a little late once in a while would
// lose that frame with a queue of one. Nodelets in the same manager get the pointer and are
// not slowed by it; every queued frame shares one serialized buffer among the subscribers.
#pragma once

#include <cstdint>

namespace embedded_stereo {

constexpr uint32_t kOutputQueue = 3;

}  // namespace embedded_stereo
