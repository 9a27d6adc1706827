// Messages a nodelet publishes every frame, reused once nobody holds them any more, so that a
// frame neither allocates its large buffers anew nor zeroes them (std::vector::resize of a
// fresh message clears every byte, and fresh pages fault in), only to overwrite them.
//
// A message is handed out again only when the pool holds the one reference left to it: every
// subscriber in the same process (nodelets get the published shared pointer itself, no copy) and
// every message_filters queue has let go, and roscpp has already serialized it for the
// subscribers in other processes (publish() does that before it returns). Whoever holds a
// ConstPtr of a published message therefore never sees it change. (A weak_ptr does not count
// as holding it: one locked after the message came back here may see a later frame.)
#pragma once

#include <cstddef>
#include <mutex>
#include <vector>

#include <boost/make_shared.hpp>
#include <boost/shared_ptr.hpp>

namespace embedded_stereo {

template <typename M>
class MessagePool {
 public:
  // At most `capacity` (>= 1) messages are kept.
  explicit MessagePool(size_t capacity = 4) : capacity_(capacity > 0 ? capacity : 1) {}

  // A message nobody else holds, its fields as the last frame left them (sized buffers keep
  // their capacity: resizing to the same size is free), or a new one. When every kept message
  // is held, the new one takes the place of the one kept longest (its holders keep it; the pool
  // forgets it), so that a subscriber holding messages for long does not stop the reuse of
  // the later ones.
  boost::shared_ptr<M> take() {
    std::lock_guard<std::mutex> lock(mutex_);
    for (const boost::shared_ptr<M>& message : messages_) {
      if (message.use_count() == 1) return message;
    }
    auto message = boost::make_shared<M>();
    if (messages_.size() < capacity_) {
      messages_.push_back(message);
    } else {
      messages_[oldest_] = message;
      oldest_ = (oldest_ + 1) % capacity_;
    }
    return message;
  }

  // Messages kept (for tests).
  size_t size() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return messages_.size();
  }

 private:
  const size_t capacity_;
  mutable std::mutex mutex_;
  std::vector<boost::shared_ptr<M>> messages_;
  size_t oldest_ = 0;  // the kept message to replace next
};

}  // namespace embedded_stereo
