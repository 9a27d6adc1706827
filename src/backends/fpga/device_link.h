// How the driver reaches the FPGA device, chosen by the `device` setting:
//   uio:/dev/uioN  a board: the two regions of a Linux UIO device mapped (map0 the registers,
//                  map1 the SRAM window), the interrupt by a blocking read with a timeout;
//   shm:NAME       the same mmap code on the shared-memory file /dev/shm/NAME that the
//                  fpga_emulator process serves (registers at offset 0, SRAM after them);
//                  it learns of CONTROL writes from a doorbell FIFO and answers with the
//                  interrupt on another (/dev/shm/NAME.kick, /dev/shm/NAME.irq), the camera
//                  interrupt on a third (/dev/shm/NAME.camera_irq);
//   model[:SPEC,...]  the emulator's device in this process (fast unit tests), with faults
//                  as fpga_emulator's --inject takes them and its cameras set up as its
//                  --camera-* options do ("camera-rate:HZ", camera_feed.h). Its clock runs
//                  virtually: waiting for the camera interrupt advances it to the next pair.
//   verilator[:SPEC,...]  the same, its core the RTL (hw/rtl/stereo_sad_core.v) under
//                  Verilator, cycle by cycle (sad_core.h): slow, for co-simulation.
// The driver code above the link is the same for all three.
#pragma once

#include <memory>
#include <string>

#include "device_memory.h"
#include "embedded_stereo/core/status.h"

namespace embedded_stereo {
namespace fpga {

enum class WaitResult {
  kInterrupt,  // the device raised its interrupt
  kTimeout,    // nothing within the time given
  kGone,       // nobody serves the device any more (the emulator process ended)
};

class DeviceLink {
 public:
  virtual ~DeviceLink() = default;
  // The mapped regions (valid for the link's lifetime).
  virtual DeviceMemory memory() = 0;
  // Tells the device that CONTROL was written (a board sees the write itself: no-op).
  // False if nobody serves the device.
  virtual bool notifyControlWrite() = 0;
  // Waits for the interrupt for at most `timeout_s` seconds.
  virtual WaitResult waitInterrupt(double timeout_s) = 0;
  // Drops interrupts already signalled (left by a run that ended after its timeout).
  virtual void drainInterrupts() = 0;
  // The same for the camera interfaces' interrupt (a pair complete, capture failed). A board
  // without a second interrupt line (uio:) polls CAMERA_STATUS instead.
  virtual WaitResult waitCameraInterrupt(double timeout_s) = 0;
  virtual void drainCameraInterrupts() = 0;
  // "uio:/dev/uio0", "shm:stereo", "model".
  virtual std::string name() const = 0;
};

// Whether `device` is written as one of the forms above (a model's faults included), without
// opening it: a misspelt setting is refused at once, an absent device is waited for.
Status checkDeviceName(const std::string& device);

// Opens the link the `device` setting names (see above). Fails with the reason (no such
// device, a region too small, no emulator serving the file).
Status openDeviceLink(const std::string& device, std::unique_ptr<DeviceLink>* link);

// Where fpga_emulator keeps shm:NAME: the shared-memory file and the two FIFOs.
std::string shmPath(const std::string& name);
std::string shmKickPath(const std::string& name);
std::string shmIrqPath(const std::string& name);
std::string shmCameraIrqPath(const std::string& name);
// Bytes of the shared-memory file: the register region, then the SRAM.
constexpr size_t kRegisterBytes = kRegisterWords * sizeof(uint16_t);
constexpr size_t kSramBytes = kSramWords * sizeof(uint16_t);

}  // namespace fpga
}  // namespace embedded_stereo
