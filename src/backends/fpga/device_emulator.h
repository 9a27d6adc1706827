// The FPGA device without the board: the behaviour of its registers (identity, CONTROL,
// STATUS, the interrupt, counters) around the SAD core model and the camera interface model,
// on whatever memory holds the two regions (a shared-memory file served by fpga_emulator, or
// memory of the process for the in-process `model` device), and the faults it can be told to
// have. The device clock (logic cycles since power-up) is advanced by the owner.
#pragma once

#include <cstdint>
#include <memory>
#include <string>

#include "camera_interface_model.h"
#include "device_memory.h"
#include "embedded_stereo/core/status.h"
#include "sad_core.h"

namespace embedded_stereo {
namespace fpga {

// Faults to inject, each on every N-th frame (0 = never). A frame is a run of START commands
// with the same FRAME_ID frame number (FRAME_ID >> kFrameIdBandBits): the driver runs a
// frame's bands with one frame number.
struct FaultInjection {
  int hang_every = 0;      // the core never finishes: BUSY until RESET, no interrupt
  int checksum_every = 0;  // RESULT_CHECKSUM does not match the results
  int bitflip_every = 0;   // one bit of a result word flips after the checksum was taken
  int exit_every = 0;      // the serving process ends mid-frame, as a vanishing device would
  // A device that lies (a bitstream bug, an upset in the logic): its checksums are right, the
  // rest is not.
  int garbage_every = 0;   // random result words, RESULT_CHECKSUM taken over them
  int input_every = 0;     // 8 input words change in SRAM before the core reads them
  int cycles_every = 0;    // CYCLES reads a random count
  int slow_ms = 0;         // every run takes this many milliseconds longer
  int camera_stop_after = 0;  // the cameras stop delivering after this many frames (a camera fault)
  bool wrong_identity = false;  // IDENTITY_MAGIC reads wrong from power-up

  // Adds one fault given as "hang:N", "checksum:N", "bitflip:N", "exit:N", "garbage:N",
  // "input:N", "cycles:N", "slow:MS", "camera-stop:N" or "identity".
  Status add(const std::string& spec);
  bool any() const;
};

// FRAME_ID = frame number << kFrameIdBandBits | band index.
constexpr int kFrameIdBandBits = 6;

class DeviceEmulator {
 public:
  // `core`: the device model or the RTL under Verilator (sad_core.h) computes the bands.
  DeviceEmulator(DeviceMemory memory, FaultInjection faults, CoreKind core = CoreKind::kModel);

  // The cameras wired to the device (before powerUp(); without it: the test pattern at
  // 30 Hz). An error when the feed's files cannot be read.
  Status attachCameras(const CameraFeedSettings& settings) { return camera_.attach(settings); }

  // Power-up state: identity, capabilities, limits, STATUS idle, counters zero, time 0.
  void powerUp();

  // What a CONTROL or CAMERA_CONTROL write, or the passing of time, led to.
  struct Outcome {
    bool interrupt = false;  // raise the interrupt (a run ended with IRQ_ENABLE set)
    int camera_interrupts = 0;  // raise the camera interrupt this many times
    bool exit = false;       // the serving process must end now (fault exit)
  };
  // Takes the command bits in CONTROL (RESET, IRQ_ACK, START; IRQ_ENABLE stays) as the
  // logic would, running a started band to its end before returning, and those of
  // CAMERA_CONTROL. Call after every CONTROL or CAMERA_CONTROL write.
  Outcome onControl();

  // Runs the device up to `cycles` of its clock (the cameras deliver what falls before).
  Outcome advanceTo(uint64_t cycles);
  // The device time of the next thing that happens by itself (UINT64_MAX: none), and now.
  uint64_t nextEvent() const { return camera_.nextEvent(); }
  uint64_t now() const { return camera_.now(); }

  const FaultInjection& faults() const { return faults_; }

 private:
  enum class FrameFault { kNone, kHang, kChecksum, kBitflip, kExit, kGarbage, kInput, kCycles };
  FrameFault faultOfRun(uint16_t frame_id);
  void run(Outcome* outcome);

  DeviceMemory memory_;
  FaultInjection faults_;
  std::unique_ptr<SadCore> core_;
  CameraInterfaceModel camera_;
  long frames_ = 0;           // frames seen (1-based once the first START arrives)
  int frame_number_ = -1;     // frame number of the last START
  FrameFault frame_fault_ = FrameFault::kNone;
  bool hung_ = false;         // a run that will never finish
};

}  // namespace fpga
}  // namespace embedded_stereo
