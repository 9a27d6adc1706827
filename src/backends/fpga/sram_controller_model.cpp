#include "sram_controller_model.h"

#include "device_memory.h"

namespace embedded_stereo {
namespace fpga {

void SramControllerModel::clockEdge(bool read_request, uint32_t read_address, bool write_request,
                                    uint32_t write_address, uint32_t write_data, bool write_two) {
  // The core saw readValid() this cycle and took the word.
  if (readValid()) answers_.pop_front();
  if (read_request && readReady()) reads_.push_back(read_address % kSramWords);
  if (write_request && writeReady()) {
    writes_.push_back({write_address % kSramWords, static_cast<uint16_t>(write_data & 0xFFFF)});
    if (write_two) writes_.push_back({(write_address + 1) % kSramWords, static_cast<uint16_t>(write_data >> 16)});
  }
  // timing.sram_clock_hz / timing.logic_clock_hz = 80 / 50 = 8 / 5.
  static_assert(timing::kSramClockHz * 5 == timing::kLogicClockHz * 8, "SRAM clock phase assumes 8:5");
  phase_ += 8;
  while (phase_ >= 5) {
    phase_ -= 5;
    sramCycle();
  }
  ++cycle_;
}

void SramControllerModel::hostRead(uint32_t address) {
  host_address_ = address % kSramWords;
  host_pending_ = true;
}

void SramControllerModel::sramCycle() {
  const bool want_read = !reads_.empty(), want_write = !writes_.empty();
  if (!want_read && !want_write) {
    // A cycle the core leaves free: the CPU bus's read, if one waits (after a turnaround from
    // writing, as the core's reads).
    if (!host_pending_) return;
    if (writing_) {
      writing_ = false;
      batch_ = 0;
      return;
    }
    host_word_ = sram_[host_address_];
    host_pending_ = false;
    host_answered_ = true;
    return;
  }
  // Stay in the direction while it has work and its batch is not full (or the other has none).
  const bool here = writing_ ? want_write : want_read;
  const bool there = writing_ ? want_read : want_write;
  if (!here || (there && batch_ >= timing::kSramBatch)) {  // this cycle turns the bus around
    writing_ = !writing_;
    batch_ = 0;
    return;
  }
  ++batch_;
  if (writing_) {
    sram_[writes_.front().address] = writes_.front().word;
    writes_.pop_front();
  } else {
    answers_.push_back({cycle_ + kReadLatency, sram_[reads_.front()]});
    reads_.pop_front();
  }
}

}  // namespace fpga
}  // namespace embedded_stereo
