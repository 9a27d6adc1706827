// fpga_emulator: serves the FPGA device on a shared-memory file, as a board would on its
// bus: the register region and the SRAM in /dev/shm/NAME, mapped by the same driver code
// (device shm:NAME); CONTROL writes are announced on /dev/shm/NAME.kick and the interrupt
// answers on /dev/shm/NAME.irq, the camera interfaces' interrupt on /dev/shm/NAME.camera_irq.
// The device clock is the wall clock since start (50 MHz cycles): the cameras deliver their
// pairs on it. Runs until SIGINT or SIGTERM (then removes the files), or until an injected
// exit fault ends it as a vanishing device would (leaving them).
//
//   fpga_emulator --device shm:NAME [--core model|verilator] [--inject hang:N|checksum:N|bitflip:N|garbage:N|input:N|cycles:N|slow:MS|exit:N|camera-stop:N|identity]...
//                 [--camera-left GLOB --camera-right GLOB] [--camera-rate HZ] [--camera-skew-us US] [--no-cameras]
#include <algorithm>
#include <cerrno>
#include <chrono>
#include <csignal>
#include <cstring>
#include <iostream>
#include <string>
#include <vector>

#include <fcntl.h>
#include <poll.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>

#include "device_emulator.h"
#include "device_link.h"

namespace {

using namespace embedded_stereo;
using namespace embedded_stereo::fpga;

volatile std::sig_atomic_t g_stop = 0;
void onSignal(int) { g_stop = 1; }

int usage(const std::string& problem) {
  std::cerr << "fpga_emulator: " << problem << "\n"
            << "usage: fpga_emulator --device shm:NAME [--core model|verilator]\n"
               "                     [--inject hang:N|checksum:N|bitflip:N|garbage:N|input:N|cycles:N|slow:MS|exit:N|camera-stop:N|identity]...\n"
               "                     [--camera-left GLOB --camera-right GLOB] [--camera-rate HZ]\n"
               "                     [--camera-skew-us US] [--no-cameras]\n"
               "Serves the FPGA stereo device on /dev/shm/NAME for the driver's shm:NAME link.\n"
               "--core: the device model computes the bands (model, the default) or the RTL\n"
               "core hw/rtl/stereo_sad_core.v under Verilator does, cycle by cycle (verilator).\n"
               "Faults (repeatable) act on every N-th frame; exit ends the process mid-frame;\n"
               "garbage returns random result words under a valid checksum, input changes input\n"
               "words in SRAM before the core reads them, cycles reports a random CYCLES;\n"
               "camera-stop:N silences the cameras after N frames. The cameras deliver grey image\n"
               "files (sorted, looped) or, without files, a moving test pattern, at HZ (30) with\n"
               "the right camera US microseconds after the left (0); --no-cameras: none wired.\n";
  return 2;
}

// Ends the process with the error of the last call.
int fail(const std::string& what) {
  std::cerr << "fpga_emulator: " << what << ": " << std::strerror(errno) << "\n";
  return 1;
}

}  // namespace

int main(int argc, char** argv) {
  std::string name;
  FaultInjection faults;
  CameraFeedSettings cameras;
  CoreKind core = CoreKind::kModel;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg.rfind("__", 0) == 0) continue;  // roslaunch's __name:=, __log:=
    if (arg == "-h" || arg == "--help") {
      usage("serves the FPGA device");
      return 0;
    }
    if (arg == "--no-cameras") {
      cameras.present = false;
      continue;
    }
    if (i + 1 >= argc) return usage("'" + arg + "' needs a value");
    const std::string value = argv[++i];
    if (arg == "--device") {
      if (value.rfind("shm:", 0) != 0 || value.size() < 5 || value.find('/') != std::string::npos) {
        return usage("--device must be shm:NAME");
      }
      name = value.substr(4);
    } else if (arg == "--core") {
      const Status s = parseCoreKind(value, &core);
      if (!s.ok()) return usage("--core: " + s.message());
    } else if (arg == "--inject") {
      const Status s = faults.add(value);
      if (!s.ok()) return usage(s.message());
    } else if (arg == "--camera-left" || arg == "--camera-right" || arg == "--camera-rate" ||
               arg == "--camera-skew-us") {
      const Status s = cameras.add(arg.substr(2) + ":" + value);
      if (!s.ok()) return usage(s.message());
    } else {
      return usage("unknown argument '" + arg + "'");
    }
  }
  if (name.empty()) return usage("--device shm:NAME is required");
  if (const Status s = cameras.check(); !s.ok()) return usage(s.message());

  const std::string memory_path = shmPath(name), kick_path = shmKickPath(name), irq_path = shmIrqPath(name),
                    camera_irq_path = shmCameraIrqPath(name);
  {  // the cameras' files are read before anything is made
    CameraFeed probe;
    if (const Status s = probe.load(cameras); !s.ok()) {
      std::cerr << "fpga_emulator: " << s.message() << "\n";
      return 1;
    }
  }
  const int fd = ::open(memory_path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0600);
  if (fd < 0) return fail("cannot create " + memory_path);
  if (::ftruncate(fd, kRegisterBytes + kSramBytes) != 0) return fail("cannot size " + memory_path);
  void* registers = ::mmap(nullptr, kRegisterBytes, PROT_READ | PROT_WRITE, MAP_SHARED, fd, 0);
  void* sram = ::mmap(nullptr, kSramBytes, PROT_READ | PROT_WRITE, MAP_SHARED, fd, kRegisterBytes);
  if (registers == MAP_FAILED || sram == MAP_FAILED) return fail("cannot map " + memory_path);
  // Fresh FIFOs: a driver still holding those of an earlier emulator sees them die.
  for (const std::string& fifo : {kick_path, irq_path, camera_irq_path}) {
    ::unlink(fifo.c_str());
    if (::mkfifo(fifo.c_str(), 0600) != 0) return fail("cannot make " + fifo);
  }
  // Read and write ends both held here: reads block instead of reporting EOF while no driver
  // is open, and interrupts never fail for want of a reader.
  const int kick_fd = ::open(kick_path.c_str(), O_RDWR | O_CLOEXEC);
  const int irq_fd = ::open(irq_path.c_str(), O_RDWR | O_NONBLOCK | O_CLOEXEC);
  const int camera_irq_fd = ::open(camera_irq_path.c_str(), O_RDWR | O_NONBLOCK | O_CLOEXEC);
  if (kick_fd < 0 || irq_fd < 0 || camera_irq_fd < 0) return fail("cannot open the FIFOs");

  DeviceEmulator device({static_cast<volatile uint16_t*>(registers), static_cast<uint16_t*>(sram)}, faults, core);
  if (const Status s = device.attachCameras(cameras); !s.ok()) {
    std::cerr << "fpga_emulator: " << s.message() << "\n";
    return 1;
  }
  device.powerUp();
  // The device clock: 50 MHz cycles of the wall clock since power-up.
  const auto powered = std::chrono::steady_clock::now();
  auto clock = [&] {
    return static_cast<uint64_t>(std::chrono::duration<double>(std::chrono::steady_clock::now() - powered).count() *
                                 timing::kLogicClockHz);
  };
  uint32_t camera_interrupts = 0;
  auto raiseCamera = [&](int count) {
    for (int k = 0; k < count; ++k) {
      ++camera_interrupts;
      if (::write(camera_irq_fd, &camera_interrupts, sizeof(camera_interrupts)) < 0 && errno != EAGAIN) return false;
    }
    return true;
  };
  std::signal(SIGINT, onSignal);
  std::signal(SIGTERM, onSignal);
  std::cout << "fpga_emulator: serving shm:" << name << " (" << memory_path << ")"
            << (faults.any() ? " with injected faults" : "") << std::endl;

  uint32_t interrupts = 0;
  while (!g_stop) {
    // Sleep until a kick, the cameras' next event (to the next millisecond) or 200 ms.
    const uint64_t next = device.nextEvent(), now = clock();
    const int wait_ms = next <= now ? 0
                        : static_cast<int>(std::min<uint64_t>(200, (next - now) / (timing::kLogicClockHz / 1000) + 1));
    struct pollfd p = {kick_fd, POLLIN, 0};
    const int n = ::poll(&p, 1, wait_ms);
    if (!raiseCamera(device.advanceTo(clock()).camera_interrupts)) return fail("camera interrupt");
    if (n <= 0) continue;  // timeout or a signal: check g_stop
    char kicks[256];
    if (::read(kick_fd, kicks, sizeof(kicks)) <= 0) continue;
    // Commands act at the device time they are taken (LATCH_CLOCK latches it).
    if (!raiseCamera(device.advanceTo(clock()).camera_interrupts)) return fail("camera interrupt");
    const DeviceEmulator::Outcome outcome = device.onControl();
    if (!raiseCamera(outcome.camera_interrupts)) return fail("camera interrupt");
    if (outcome.exit) {
      std::cout << "fpga_emulator: injected exit fault: ending mid-frame" << std::endl;
      ::_exit(3);
    }
    if (outcome.interrupt) {
      ++interrupts;
      if (::write(irq_fd, &interrupts, sizeof(interrupts)) < 0 && errno != EAGAIN) return fail("interrupt");
    }
  }
  for (const std::string& path : {memory_path, kick_path, irq_path, camera_irq_path}) ::unlink(path.c_str());
  std::cout << "fpga_emulator: stopped" << std::endl;
  return 0;
}
