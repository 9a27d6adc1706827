#include "sad_core.h"

#include "sad_core_model.h"
#include "timing_model.h"
#include "verilated_sad_core.h"

namespace embedded_stereo {
namespace fpga {
namespace {

class ModelCore : public SadCore {
 public:
  explicit ModelCore(uint16_t* sram) : sram_(sram) {}
  CoreRun run(const BandRegisters& band, uint16_t) override {
    CoreRun r;
    r.error = checkBand(band);
    if (r.error != error::NONE) return r;
    const CoreChecksums sums = runSadCore(band, sram_, &scratch_);
    r.checksum = sums.result;
    r.input_left = sums.input_left;
    r.input_right = sums.input_right;
    r.cycles = static_cast<uint32_t>(runTiming(band).cycles);
    return r;
  }

 private:
  uint16_t* sram_;
  SadCoreScratch scratch_;
};

// The registers go to the RTL over the bus as the host wrote them, START, then the clock
// runs until the core is idle again and the results are read back over the bus.
class RtlCore : public SadCore {
 public:
  explicit RtlCore(uint16_t* sram) : core_(sram) { core_.powerUp(); }
  CoreRun run(const BandRegisters& band, uint16_t frame_id) override {
    core_.busWrite(reg::FRAME_ID, frame_id);
    for (const BandRegisters::RegisterValue& r : band.registerValues()) core_.busWrite(r.first, r.second);
    core_.busWrite(reg::CONTROL, bits::CONTROL_START);
    // The longest band (7000 rows of 640 pixels, 32 passes a row) is well under 2^32 cycles.
    core_.runWhileBusy(uint64_t(1) << 32);
    CoreRun r;
    const uint16_t status = core_.busRead(reg::STATUS);
    r.error = (status & bits::STATUS_ERROR) ? static_cast<uint16_t>((status >> bits::STATUS_ERROR_CODE_SHIFT) & 0xFF)
                                            : static_cast<uint16_t>(error::NONE);
    auto read32 = [this](uint32_t lo) { return core_.busRead(lo) | (uint32_t(core_.busRead(lo + 1)) << 16); };
    r.checksum = read32(reg::RESULT_CHECKSUM_LO);
    r.input_left = read32(reg::INPUT_CHECKSUM_LEFT_LO);
    r.input_right = read32(reg::INPUT_CHECKSUM_RIGHT_LO);
    r.cycles = read32(reg::CYCLES_LO);
    core_.busWrite(reg::CONTROL, bits::CONTROL_IRQ_ACK);
    return r;
  }

 private:
  VerilatedSadCore core_;
};

}  // namespace

Status parseCoreKind(const std::string& name, CoreKind* kind) {
  if (name == "model") {
    *kind = CoreKind::kModel;
  } else if (name == "verilator") {
    *kind = CoreKind::kVerilator;
  } else {
    return Status::Error("core '" + name + "': use model or verilator");
  }
  return Status::Ok();
}

const char* toString(CoreKind kind) { return kind == CoreKind::kModel ? "model" : "verilator"; }

std::unique_ptr<SadCore> makeSadCore(CoreKind kind, uint16_t* sram) {
  if (kind == CoreKind::kVerilator) return std::unique_ptr<SadCore>(new RtlCore(sram));
  return std::unique_ptr<SadCore>(new ModelCore(sram));
}

}  // namespace fpga
}  // namespace embedded_stereo
