// Fletcher-32 over 16-bit words: the device's RESULT_CHECKSUM, computed by the core over the
// result words it writes and by the driver over the words it reads back; its INPUT_CHECKSUM_*
// and the camera interfaces' line checksums over the pixel words they read and write.
#pragma once

#include <cstddef>
#include <cstdint>

namespace embedded_stereo {
namespace fpga {

// Fed a word or a run at a time; both give the same sums for the same words in the same order.
class Fletcher32 {
 public:
  void add(uint16_t word) {
    sum1_ += word;
    sum2_ += sum1_;
    if (++pending_ == 359) fold();  // the sums stay below 2^32
  }
  // The same as add() of each word; long runs go through vector instructions.
  void add(const uint16_t* words, size_t count);
  // add(words, count), copying the words to `copy` as they are read (each read once).
  void addCopying(const uint16_t* words, size_t count, uint16_t* copy);
  // The same as add() of a run of `count` words whose own Fletcher-32 is `value` (a
  // checksum of that run from elsewhere: the camera interfaces' line checksums), without the
  // words.
  void addSummed(uint32_t value, size_t count);
  uint32_t value() {
    fold();
    return (sum2_ << 16) | sum1_;
  }

 private:
  void addRun(const uint16_t* words, size_t count, uint16_t* copy);
  void fold() {
    sum1_ %= 65535;
    sum2_ %= 65535;
    pending_ = 0;
  }
  uint32_t sum1_ = 0, sum2_ = 0;
  int pending_ = 0;
};

}  // namespace fpga
}  // namespace embedded_stereo
