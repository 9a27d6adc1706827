#include "device_emulator.h"

#include <chrono>
#include <cstdlib>
#include <random>
#include <thread>

#include "sad_core_model.h"

namespace embedded_stereo {
namespace fpga {

Status FaultInjection::add(const std::string& spec) {
  if (spec == "identity") {
    wrong_identity = true;
    return Status::Ok();
  }
  const auto colon = spec.find(':');
  const std::string kind = spec.substr(0, colon);
  int* target = kind == "hang" ? &hang_every : kind == "checksum" ? &checksum_every
              : kind == "bitflip" ? &bitflip_every : kind == "exit" ? &exit_every
              : kind == "garbage" ? &garbage_every : kind == "input" ? &input_every
              : kind == "cycles" ? &cycles_every
              : kind == "slow" ? &slow_ms : kind == "camera-stop" ? &camera_stop_after : nullptr;
  if (!target || colon == std::string::npos) {
    return Status::Error("fault '" + spec + "': use hang:N, checksum:N, bitflip:N, exit:N, garbage:N, input:N, cycles:N, "
                         "slow:MS, camera-stop:N or identity");
  }
  char* end = nullptr;
  const long n = std::strtol(spec.c_str() + colon + 1, &end, 10);
  if (*end != '\0' || n < 1 || n > 1000000) {
    return Status::Error("fault '" + spec + "': the number must be a whole number >= 1");
  }
  *target = static_cast<int>(n);
  return Status::Ok();
}

bool FaultInjection::any() const {
  return hang_every || checksum_every || bitflip_every || exit_every || garbage_every || input_every || cycles_every ||
         slow_ms || camera_stop_after || wrong_identity;
}

DeviceEmulator::DeviceEmulator(DeviceMemory memory, FaultInjection faults, CoreKind core)
    : memory_(memory), faults_(faults), core_(makeSadCore(core, memory.sram)),
      camera_(memory, faults.camera_stop_after) {}

void DeviceEmulator::powerUp() {
  for (uint32_t i = 0; i < kRegisterWords; ++i) memory_.write(i, 0);
  memory_.write(reg::IDENTITY_MAGIC, faults_.wrong_identity ? static_cast<uint16_t>(~kMagic) : kMagic);
  memory_.write(reg::IDENTITY_VERSION, kVersion);
  memory_.write(reg::CAPABILITIES,
                (limits::kPrefilterNone ? bits::CAPABILITIES_PREFILTER_NONE : 0) |
                    (limits::kPrefilterXSobel ? bits::CAPABILITIES_PREFILTER_XSOBEL : 0) |
                    bits::CAPABILITIES_RIGHT_VIEW | bits::CAPABILITIES_SECOND_BEST |
                    bits::CAPABILITIES_NEIGHBOUR_COSTS | bits::CAPABILITIES_COST_FLAGS |
                    bits::CAPABILITIES_COMPACT | bits::CAPABILITIES_OVERLAP |
                    (camera_.present() ? bits::CAPABILITIES_CAMERA_LEFT | bits::CAPABILITIES_CAMERA_RIGHT : 0));
  memory_.write(reg::LIMIT_MAX_WIDTH, limits::kMaxWidth);
  memory_.write(reg::LIMIT_MAX_RANGE, limits::kMaxRange);
  uint16_t windows = 0;
  for (int w = limits::kMinWindow; w <= limits::kMaxWindow; w += 2) windows |= 1u << (w / 2);
  memory_.write(reg::LIMIT_WINDOWS, windows);
  memory_.write(reg::LIMIT_PARALLEL, limits::kParallelDisparities);
  camera_.powerUp();
  hung_ = false;
  deviceBarrier();
}

DeviceEmulator::FrameFault DeviceEmulator::faultOfRun(uint16_t frame_id) {
  const int number = frame_id >> kFrameIdBandBits;
  if (number != frame_number_) {  // the first band of a new frame
    frame_number_ = number;
    ++frames_;
    auto every = [this](int n) { return n > 0 && frames_ % n == 0; };
    frame_fault_ = every(faults_.exit_every)       ? FrameFault::kExit
                   : every(faults_.hang_every)     ? FrameFault::kHang
                   : every(faults_.checksum_every) ? FrameFault::kChecksum
                   : every(faults_.bitflip_every)  ? FrameFault::kBitflip
                   : every(faults_.garbage_every)  ? FrameFault::kGarbage
                   : every(faults_.input_every)    ? FrameFault::kInput
                   : every(faults_.cycles_every)   ? FrameFault::kCycles
                                                   : FrameFault::kNone;
  }
  return frame_fault_;
}

DeviceEmulator::Outcome DeviceEmulator::onControl() {
  deviceBarrier();
  Outcome outcome;
  const uint16_t control = memory_.read(reg::CONTROL);
  uint16_t status = memory_.read(reg::STATUS);
  if (control & bits::CONTROL_RESET) {
    hung_ = false;
    status = 0;
    memory_.write(reg::RESETS, static_cast<uint16_t>(memory_.read(reg::RESETS) + 1));
  }
  if (control & bits::CONTROL_IRQ_ACK) status &= ~bits::STATUS_IRQ_PENDING;
  memory_.write(reg::STATUS, status);
  // The command bits are taken; IRQ_ENABLE stays as written.
  memory_.write(reg::CONTROL, control & bits::CONTROL_IRQ_ENABLE);
  if ((control & bits::CONTROL_START) && !(status & bits::STATUS_BUSY)) run(&outcome);
  if (camera_.onControl()) ++outcome.camera_interrupts;
  deviceBarrier();
  return outcome;
}

DeviceEmulator::Outcome DeviceEmulator::advanceTo(uint64_t cycles) {
  Outcome outcome;
  outcome.camera_interrupts = camera_.advanceTo(cycles);
  return outcome;
}

void DeviceEmulator::run(Outcome* outcome) {
  const uint16_t frame_id = memory_.read(reg::FRAME_ID);
  const FrameFault fault = faultOfRun(frame_id);
  memory_.write(reg::STATUS, bits::STATUS_BUSY);
  if (fault == FrameFault::kExit) {
    outcome->exit = true;
    return;
  }
  if (fault == FrameFault::kHang) {
    hung_ = true;  // BUSY until RESET
    return;
  }
  const BandRegisters band = BandRegisters::read(memory_);
  // The camera interfaces own their frame buffers while CAMERA_BUFFERS > 0: the arbiter in
  // front of the SRAM refuses a band whose results would go into them before the core starts.
  // Its input bands may lie there: the core reads a pair the host holds where the cameras
  // wrote it.
  CoreRun result;
  if (checkBand(band) == error::NONE && camera_.overlapsFrameBuffers(band.result_base, band.resultWords())) {
    result.error = error::BAD_MEMORY;
  } else {
    if (fault == FrameFault::kInput && checkBand(band) == error::NONE) {
      // As a disturbed SRAM or another master scribbling would leave them: 8 words of the left
      // band at random, all of them words the sweeps read.
      std::mt19937 random(frame_id);
      for (int i = 0; i < 8; ++i) {
        const uint32_t row = random() % band.height, word = random() % ((band.width + 1) / 2);
        memory_.sram[band.left_base + row * band.stride + word] ^= static_cast<uint16_t>(1 + random() % 0xFFFF);
      }
    }
    result = core_->run(band, frame_id);
  }
  const uint16_t code = result.error;
  uint16_t status = 0;
  if (code != error::NONE) {
    status = bits::STATUS_ERROR | static_cast<uint16_t>(code << bits::STATUS_ERROR_CODE_SHIFT);
    memory_.write(reg::RUNS_FAILED, static_cast<uint16_t>(memory_.read(reg::RUNS_FAILED) + 1));
  } else {
    uint32_t checksum = result.checksum;
    if (fault == FrameFault::kChecksum) checksum ^= 0x00010001u;
    std::mt19937 random(frame_id);
    if (fault == FrameFault::kGarbage) {
      uint16_t* words = memory_.sram + band.result_base;
      for (uint32_t i = 0; i < band.resultWords(); ++i) words[i] = static_cast<uint16_t>(random());
      Fletcher32 sum;
      sum.add(words, band.resultWords());
      checksum = sum.value();
    }
    if (fault == FrameFault::kCycles) result.cycles = random();
    if (fault == FrameFault::kBitflip) {
      // A bit of the middle result row's best cost, as a disturbed SRAM write would leave it.
      const uint32_t row = band.output_rows / 2, x = band.width / 2;
      memory_.sram[band.result_base + result::wordOffset(row, result::BEST_COST, band.result_words, band.width, x)] ^= 0x0004;
    }
    if (faults_.slow_ms > 0) std::this_thread::sleep_for(std::chrono::milliseconds(faults_.slow_ms));
    memory_.write32(reg::RESULT_CHECKSUM_LO, checksum);
    memory_.write32(reg::INPUT_CHECKSUM_LEFT_LO, result.input_left);
    memory_.write32(reg::INPUT_CHECKSUM_RIGHT_LO, result.input_right);
    memory_.write32(reg::CYCLES_LO, result.cycles);
    memory_.write(reg::RESULT_FRAME_ID, frame_id);
    memory_.write(reg::RUNS_DONE, static_cast<uint16_t>(memory_.read(reg::RUNS_DONE) + 1));
    status = bits::STATUS_DONE;
  }
  if (memory_.read(reg::CONTROL) & bits::CONTROL_IRQ_ENABLE) {
    status |= bits::STATUS_IRQ_PENDING;
    outcome->interrupt = true;
  }
  deviceBarrier();
  memory_.write(reg::STATUS, status);
}

}  // namespace fpga
}  // namespace embedded_stereo
