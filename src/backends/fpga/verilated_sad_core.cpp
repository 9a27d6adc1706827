#include "verilated_sad_core.h"

#include "Vstereo_sad_core.h"
#include "Vstereo_sad_core_modern.h"
#include "Vstereo_sad_core_no_multipliers.h"
#include "device_memory.h"
#include "verilated.h"

namespace embedded_stereo {
namespace fpga {

template <class Top>
BasicVerilatedSadCore<Top>::BasicVerilatedSadCore(uint16_t* sram)
    : context_(new VerilatedContext), top_(new Top(context_.get())), memory_(sram) {
  top_->clk = 0;
  top_->reset = 0;
  top_->bus_write = 0;
  top_->bus_read = 0;
  top_->eval();
}

template <class Top>
BasicVerilatedSadCore<Top>::~BasicVerilatedSadCore() {
  top_->final();
}

template <class Top>
void BasicVerilatedSadCore<Top>::tick() {
  // The controller's answers for this cycle, then the rising edge (requests taken by both sides).
  top_->read_ready = memory_.readReady();
  top_->read_valid = memory_.readValid();
  top_->read_data = memory_.readData();
  top_->write_ready = memory_.writeReady();
  top_->write_idle = memory_.writeIdle();
  top_->eval();
  const bool read_request = top_->read_request, write_request = top_->write_request, write_two = top_->write_two;
  const uint32_t read_address = top_->read_address, write_address = top_->write_address;
  const uint32_t write_data = top_->write_data;
  top_->clk = 1;
  top_->eval();
  memory_.clockEdge(read_request, read_address, write_request, write_address, write_data, write_two);
  top_->clk = 0;
  top_->eval();
}

template <class Top>
void BasicVerilatedSadCore<Top>::powerUp() {
  top_->reset = 1;
  for (int i = 0; i < 4; ++i) tick();
  top_->reset = 0;
  tick();
}

// An access holds the bus for cpu_bus_word_ns: 1.85 logic cycles at 50 MHz, the strobe in
// the first of them.
static_assert(static_cast<long>(timing::kLogicClockHz) % 1000000 == 0, "the bus phase counts MHz");
static int busAccessCycles(int* phase) {
  *phase += timing::kCpuBusWordNs * static_cast<int>(timing::kLogicClockHz / 1e6);  // ns x MHz = 1/1000 cycles
  const int cycles = *phase / 1000;
  *phase %= 1000;
  return cycles < 1 ? 1 : cycles;
}

template <class Top>
void BasicVerilatedSadCore<Top>::busWrite(uint32_t offset, uint16_t value) {
  const int n = busAccessCycles(&bus_phase_);
  top_->bus_address = offset & 0x7FFF;
  top_->bus_write_data = value;
  top_->bus_write = 1;
  tick();
  top_->bus_write = 0;
  for (int i = 1; i < n; ++i) tick();
}

template <class Top>
uint16_t BasicVerilatedSadCore<Top>::busRead(uint32_t offset) {
  const int n = busAccessCycles(&bus_phase_);
  top_->bus_address = offset & 0x7FFF;
  top_->bus_read = 1;
  tick();
  top_->bus_read = 0;
  const uint16_t value = top_->bus_read_data;
  for (int i = 1; i < n; ++i) tick();
  return value;
}

template <class Top>
bool BasicVerilatedSadCore<Top>::interrupt() const { return top_->irq; }

template <class Top>
uint64_t BasicVerilatedSadCore<Top>::runWhileBusy(uint64_t max_cycles, HostReads* reads) {
  if (reads) {
    reads->got.clear();
    reads->last_cycle = 0;
  }
  uint64_t n = 0, next_access = 0;
  int phase = 0;
  bool waiting = false;  // an access issued, its answer not yet in
  // The core's busy line, not the interrupt (IRQ_ENABLE may be clear).
  while (n < max_cycles && top_->busy) {
    if (reads && waiting && memory_.hostAnswered()) {
      reads->got.push_back(memory_.takeHostAnswer());
      waiting = false;
      if (reads->got.size() == reads->words) reads->last_cycle = n;
    }
    if (reads && !waiting && reads->got.size() < reads->words && n >= next_access) {
      memory_.hostRead(reads->first + static_cast<uint32_t>(reads->got.size()));
      waiting = true;
      next_access = n + busAccessCycles(&phase);
    }
    tick();
    ++n;
  }
  return n;
}

template class BasicVerilatedSadCore<Vstereo_sad_core>;
template class BasicVerilatedSadCore<Vstereo_sad_core_modern>;
template class BasicVerilatedSadCore<Vstereo_sad_core_no_multipliers>;

}  // namespace fpga
}  // namespace embedded_stereo
