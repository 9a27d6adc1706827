// What a nodelet's input synchronisation did (InputSync), for its diagnostics.
#pragma once

#include <array>
#include <string>

namespace embedded_stereo {

struct SyncStatistics {
  std::array<std::string, 4> inputs;  // topic of each input, e.g. "left/image_rect"
  std::array<long, 4> received{};     // messages received per input
  // Messages that found no partner: dropped by the synchroniser (queue full, or older than
  // a set it emitted) or discarded by a reset. They produce no output.
  std::array<long, 4> unpaired{};
  long sets = 0;    // synchronised sets handed to the nodelet
  long resets = 0;  // resets after a jump back in time
  std::string last_reset;  // why the last reset happened
};

}  // namespace embedded_stereo
