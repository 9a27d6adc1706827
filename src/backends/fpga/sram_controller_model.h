// The device memory as the RTL core sees it (hw/rtl/stereo_sad_core.v's SRAM ports), cycle by
// cycle: the SRAM controller of the board, with the external SRAM at its own clock
// (timing.sram_clock_hz, 80 MHz) behind request queues, serving one word an SRAM cycle and
// batching reads and writes timing.sram_batch at a time with one turnaround cycle between
// (thesis eq. 2.1); read words come back in order a fixed latency later. It reads and writes
// the same SRAM words the host sees (DeviceMemory::sram). The CPU bus reaches the SRAM through
// it too (CAPABILITIES.OVERLAP): a host read is served in an SRAM cycle the core's queues leave
// free, so the host reads one band's results while the core runs the next.
#pragma once

#include <cstdint>
#include <deque>

namespace embedded_stereo {
namespace fpga {

class SramControllerModel {
 public:
  // Logic cycles from an SRAM read to its word at the core (the clock crossing).
  static constexpr int kReadLatency = 2;
  static constexpr int kQueueWords = 8;

  explicit SramControllerModel(uint16_t* sram) : sram_(sram) {}

  // What the core sees before the next rising edge of the logic clock.
  bool readReady() const { return reads_.size() < kQueueWords; }
  bool writeReady() const { return writes_.size() + 2 <= kQueueWords; }
  bool writeIdle() const { return writes_.empty(); }
  bool readValid() const { return !answers_.empty() && answers_.front().due <= cycle_; }
  uint16_t readData() const { return readValid() ? answers_.front().word : 0; }

  // The rising edge: what the core requested (taken if it was ready), then the SRAM cycles
  // of one logic cycle.
  void clockEdge(bool read_request, uint32_t read_address, bool write_request, uint32_t write_address,
                 uint32_t write_data, bool write_two);

  // The CPU bus's port: one read at a time (the bus waits for its answer).
  bool hostIdle() const { return !host_pending_ && !host_answered_; }
  void hostRead(uint32_t address);
  // The answer of the last hostRead(), once there (taken by reading it).
  bool hostAnswered() const { return host_answered_; }
  uint16_t takeHostAnswer() {
    host_answered_ = false;
    return host_word_;
  }

 private:
  struct Write { uint32_t address; uint16_t word; };
  struct Answer { uint64_t due; uint16_t word; };
  void sramCycle();

  uint16_t* sram_;
  std::deque<uint32_t> reads_;
  std::deque<Write> writes_;
  std::deque<Answer> answers_;
  uint64_t cycle_ = 0;
  int phase_ = 0;          // SRAM clock phase: 8 SRAM cycles every 5 logic cycles
  bool writing_ = false;   // direction of the SRAM bus
  int batch_ = 0;          // words served in this direction since the last turnaround
  uint32_t host_address_ = 0;
  bool host_pending_ = false, host_answered_ = false;
  uint16_t host_word_ = 0;
};

}  // namespace fpga
}  // namespace embedded_stereo
