// The SAD core of the device as the emulator runs it, behind the same registers either way:
//   model      the device model (sad_core_model.cpp) with the timing model's cycle count;
//   verilator  the RTL core (hw/rtl/stereo_sad_core.v) under Verilator, clocked cycle by cycle
//              against a model of the SRAM controller and driven over a model of the 16-bit
//              CPU bus; its cycle count is the one it measured.
#pragma once

#include <cstdint>
#include <memory>
#include <string>

#include "device_memory.h"
#include "embedded_stereo/core/status.h"

namespace embedded_stereo {
namespace fpga {

enum class CoreKind { kModel, kVerilator };
// "model" or "verilator".
Status parseCoreKind(const std::string& name, CoreKind* kind);
const char* toString(CoreKind kind);

// What one run of a band left in the core's registers.
struct CoreRun {
  uint16_t error = 0;     // error::NONE, or why the core refused the band
  uint32_t checksum = 0;  // RESULT_CHECKSUM
  uint32_t input_left = 0, input_right = 0;  // INPUT_CHECKSUM_LEFT, INPUT_CHECKSUM_RIGHT
  uint32_t cycles = 0;    // CYCLES
};

class SadCore {
 public:
  virtual ~SadCore() = default;
  // Runs the band (the registers the host wrote) on the SRAM to its end.
  virtual CoreRun run(const BandRegisters& band, uint16_t frame_id) = 0;
};

// The core of `kind` on `sram` (kSramWords words).
std::unique_ptr<SadCore> makeSadCore(CoreKind kind, uint16_t* sram);

}  // namespace fpga
}  // namespace embedded_stereo
