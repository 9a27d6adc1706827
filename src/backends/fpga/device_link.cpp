#include "device_link.h"

#include <cerrno>
#include <chrono>
#include <csignal>
#include <cstring>
#include <fstream>
#include <sstream>
#include <thread>
#include <vector>

#include <fcntl.h>
#include <poll.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>

#include "device_emulator.h"

namespace embedded_stereo {
namespace fpga {
namespace {

std::string errnoText() { return std::strerror(errno); }

// Writes to a FIFO nobody reads must fail with EPIPE, not kill the process.
void ignoreSigpipe() {
  struct sigaction current;
  if (sigaction(SIGPIPE, nullptr, &current) == 0 && current.sa_handler == SIG_DFL) {
    std::signal(SIGPIPE, SIG_IGN);
  }
}

// A device reached through mmap: a UIO device node, any file laid out like one, or the
// emulator's shared-memory file.
class MmapLink : public DeviceLink {
 public:
  ~MmapLink() override {
    if (registers_ != MAP_FAILED) ::munmap(registers_, kRegisterBytes);
    if (sram_ != MAP_FAILED) ::munmap(sram_, kSramBytes);
    for (int fd : {memory_fd_, irq_fd_, kick_fd_, camera_irq_fd_}) {
      if (fd >= 0) ::close(fd);
    }
  }

  // `registers_offset`, `sram_offset`: where the two regions start in the file.
  Status map(const std::string& path, int flags, off_t registers_offset, off_t sram_offset) {
    memory_fd_ = ::open(path.c_str(), flags | O_CLOEXEC);
    if (memory_fd_ < 0) return Status::Error("cannot open " + path + ": " + errnoText());
    struct stat info;
    if (::fstat(memory_fd_, &info) != 0) return Status::Error("cannot stat " + path + ": " + errnoText());
    if (S_ISREG(info.st_mode) &&
        info.st_size < static_cast<off_t>(std::max<size_t>(registers_offset + kRegisterBytes, sram_offset + kSramBytes))) {
      return Status::Error(path + " is too small for the device's registers and SRAM");
    }
    registers_ = ::mmap(nullptr, kRegisterBytes, PROT_READ | PROT_WRITE, MAP_SHARED, memory_fd_, registers_offset);
    sram_ = ::mmap(nullptr, kSramBytes, PROT_READ | PROT_WRITE, MAP_SHARED, memory_fd_, sram_offset);
    if (registers_ == MAP_FAILED || sram_ == MAP_FAILED) {
      return Status::Error("cannot map the device regions of " + path + ": " + errnoText());
    }
    return Status::Ok();
  }

  static Status openUio(const std::string& path, std::unique_ptr<DeviceLink>* out) {
    std::unique_ptr<MmapLink> link(new MmapLink);
    link->name_ = "uio:" + path;
    // UIO exposes map N at offset N * page size; sysfs says how large each map is.
    const off_t page = ::sysconf(_SC_PAGESIZE);
    const std::string node = path.substr(path.find_last_of('/') + 1);
    for (int map = 0; map < 2; ++map) {
      std::ifstream size_file("/sys/class/uio/" + node + "/maps/map" + std::to_string(map) + "/size");
      unsigned long size = 0;
      if (size_file >> std::hex >> size &&
          size < (map == 0 ? kRegisterBytes : kSramBytes)) {
        return Status::Error(path + ": map" + std::to_string(map) + " is smaller than the device needs");
      }
    }
    Status s = link->map(path, O_RDWR, 0, page);
    if (!s.ok()) return s;
    struct stat info;
    ::fstat(link->memory_fd_, &info);
    if (S_ISCHR(info.st_mode)) {
      link->irq_fd_ = ::dup(link->memory_fd_);  // UIO: read() blocks for the interrupt
      link->irq_reenable_ = true;
      ::fcntl(link->irq_fd_, F_SETFL, ::fcntl(link->irq_fd_, F_GETFL) | O_NONBLOCK);
    }  // a plain file has no interrupt: STATUS is polled instead
    *out = std::move(link);
    return Status::Ok();
  }

  static Status openShm(const std::string& name, std::unique_ptr<DeviceLink>* out) {
    std::unique_ptr<MmapLink> link(new MmapLink);
    link->name_ = "shm:" + name;
    if (::access(shmPath(name).c_str(), F_OK) != 0) {
      return Status::Error("no fpga_emulator serves shm:" + name + " (no " + shmPath(name) + ")");
    }
    Status s = link->map(shmPath(name), O_RDWR, 0, kRegisterBytes);
    if (!s.ok()) return s;
    ignoreSigpipe();
    link->kick_fd_ = ::open(shmKickPath(name).c_str(), O_WRONLY | O_NONBLOCK | O_CLOEXEC);
    if (link->kick_fd_ < 0) {
      return Status::Error("no fpga_emulator serves shm:" + name + " (" + shmKickPath(name) + ": " +
                           errnoText() + ")");
    }
    link->irq_fd_ = ::open(shmIrqPath(name).c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC);
    if (link->irq_fd_ < 0) return Status::Error("cannot open " + shmIrqPath(name) + ": " + errnoText());
    // An emulator of before the camera interfaces has no camera FIFO: CAMERA_STATUS is polled.
    link->camera_irq_fd_ = ::open(shmCameraIrqPath(name).c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC);
    *out = std::move(link);
    return Status::Ok();
  }

  DeviceMemory memory() override {
    return {static_cast<volatile uint16_t*>(registers_), static_cast<uint16_t*>(sram_)};
  }

  bool notifyControlWrite() override {
    deviceBarrier();
    if (kick_fd_ < 0) return true;
    const char kick = 'k';
    return ::write(kick_fd_, &kick, 1) == 1 || errno == EAGAIN;  // EPIPE: nobody reads
  }

  WaitResult waitInterrupt(double timeout_s) override {
    return wait(irq_fd_, irq_reenable_, reg::STATUS, bits::STATUS_DONE | bits::STATUS_ERROR, timeout_s);
  }

  void drainInterrupts() override { drain(irq_fd_, irq_reenable_); }

  WaitResult waitCameraInterrupt(double timeout_s) override {
    return wait(camera_irq_fd_, false, reg::CAMERA_STATUS,
                bits::CAMERA_STATUS_READY_0 | bits::CAMERA_STATUS_READY_1 | bits::CAMERA_STATUS_ERROR, timeout_s);
  }

  void drainCameraInterrupts() override { drain(camera_irq_fd_, false); }

  std::string name() const override { return name_; }

 private:
  MmapLink() = default;

  // Waits on interrupt file `fd` (UIO: re-enabled after each), or without one polls register
  // `status` for `mask`.
  WaitResult wait(int fd, bool reenable_after, uint32_t status, uint16_t mask, double timeout_s) {
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
    if (fd < 0) {  // no interrupt line: poll the status register
      while (std::chrono::steady_clock::now() < deadline) {
        if (memory().read(status) & mask) return WaitResult::kInterrupt;
        std::this_thread::sleep_for(std::chrono::microseconds(100));
      }
      return WaitResult::kTimeout;
    }
    while (true) {
      const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(deadline - std::chrono::steady_clock::now());
      struct pollfd p = {fd, POLLIN, 0};
      const int n = ::poll(&p, 1, static_cast<int>(std::max<long>(left.count(), 0)));
      if (n < 0 && errno == EINTR) continue;
      if (n <= 0) return WaitResult::kTimeout;
      if (p.revents & POLLIN) {
        uint32_t counts[16];
        if (::read(fd, counts, sizeof(counts)) > 0) {
          if (reenable_after) reenable();
          deviceBarrier();
          return WaitResult::kInterrupt;
        }
      }
      if (p.revents & (POLLHUP | POLLERR)) return WaitResult::kGone;
    }
  }

  void drain(int fd, bool reenable_after) {
    if (fd < 0) return;
    uint32_t counts[16];
    while (::read(fd, counts, sizeof(counts)) > 0) {
    }
    if (reenable_after) reenable();
  }
  void reenable() {
    const uint32_t one = 1;  // UIO: writing 1 unmasks the interrupt
    if (::write(irq_fd_, &one, sizeof(one)) < 0) {
      // devices without an irqcontrol callback refuse it; their interrupt stays enabled
    }
  }

  std::string name_;
  int memory_fd_ = -1, irq_fd_ = -1, kick_fd_ = -1, camera_irq_fd_ = -1;
  bool irq_reenable_ = false;
  void* registers_ = MAP_FAILED;
  void* sram_ = MAP_FAILED;
};

// The emulator's device in this process (its core the device model, or the RTL under
// Verilator): CONTROL writes run it at once; its clock runs virtually, advanced while the
// host waits for the camera interrupt.
class ModelLink : public DeviceLink {
 public:
  ModelLink(const FaultInjection& faults, CoreKind core)
      : registers_(kRegisterWords), sram_(kSramWords),
        emulator_({registers_.data(), sram_.data()}, faults, core), core_(core) {}

  Status powerUp(const CameraFeedSettings& cameras) {
    const Status s = emulator_.attachCameras(cameras);
    if (!s.ok()) return s;
    emulator_.powerUp();
    return Status::Ok();
  }

  DeviceMemory memory() override { return {registers_.data(), sram_.data()}; }

  bool notifyControlWrite() override {
    if (gone_) return false;
    const DeviceEmulator::Outcome outcome = emulator_.onControl();
    if (outcome.exit) gone_ = true;
    if (outcome.interrupt) ++pending_;
    camera_pending_ += outcome.camera_interrupts;
    return true;
  }

  // Virtual time: the clock jumps to the next thing the cameras do, up to the timeout.
  WaitResult waitCameraInterrupt(double timeout_s) override {
    if (gone_) return WaitResult::kGone;
    const uint64_t deadline =
        emulator_.now() + static_cast<uint64_t>(std::max(timeout_s, 0.0) * timing::kLogicClockHz);
    while (camera_pending_ == 0) {
      const uint64_t next = std::min(emulator_.nextEvent(), deadline);
      camera_pending_ += emulator_.advanceTo(next).camera_interrupts;
      if (next >= deadline) break;
    }
    if (camera_pending_ == 0) return WaitResult::kTimeout;
    camera_pending_ = 0;
    return WaitResult::kInterrupt;
  }

  void drainCameraInterrupts() override { camera_pending_ = 0; }

  WaitResult waitInterrupt(double timeout_s) override {
    if (pending_ > 0) {
      pending_ = 0;
      return WaitResult::kInterrupt;
    }
    if (gone_) return WaitResult::kGone;
    std::this_thread::sleep_for(std::chrono::duration<double>(timeout_s));
    return WaitResult::kTimeout;
  }

  void drainInterrupts() override { pending_ = 0; }
  std::string name() const override { return toString(core_); }

 private:
  std::vector<uint16_t> registers_, sram_;
  DeviceEmulator emulator_;
  CoreKind core_;
  int pending_ = 0, camera_pending_ = 0;
  bool gone_ = false;
};

}  // namespace

std::string shmPath(const std::string& name) { return "/dev/shm/" + name; }
std::string shmKickPath(const std::string& name) { return "/dev/shm/" + name + ".kick"; }
std::string shmIrqPath(const std::string& name) { return "/dev/shm/" + name + ".irq"; }
std::string shmCameraIrqPath(const std::string& name) { return "/dev/shm/" + name + ".camera_irq"; }

// "model[:SPEC,...]" or "verilator[:SPEC,...]": the core, and the faults and camera settings.
static bool isInProcess(const std::string& device, CoreKind* core) {
  for (CoreKind kind : {CoreKind::kModel, CoreKind::kVerilator}) {
    const std::string name = toString(kind);
    if (device == name || device.rfind(name + ":", 0) == 0) {
      *core = kind;
      return true;
    }
  }
  return false;
}

static Status parseModelSpecs(const std::string& device, FaultInjection* faults, CameraFeedSettings* cameras) {
  const size_t colon = device.find(':');
  std::stringstream specs(colon == std::string::npos ? "" : device.substr(colon + 1));
  std::string spec;
  while (std::getline(specs, spec, ',')) {
    const Status s = CameraFeedSettings::isCameraSpec(spec) ? cameras->add(spec) : faults->add(spec);
    if (!s.ok()) return s;
  }
  return Status::Ok();
}

Status checkDeviceName(const std::string& device) {
  if (device.rfind("uio:", 0) == 0 && device.size() > 4) return Status::Ok();
  if (device.rfind("shm:", 0) == 0 && device.size() > 4) {
    return device.find('/') == std::string::npos
               ? Status::Ok()
               : Status::Error("device '" + device + "': NAME must not hold '/'");
  }
  FaultInjection faults;
  CameraFeedSettings cameras;
  CoreKind core;
  if (isInProcess(device, &core)) return parseModelSpecs(device, &faults, &cameras);
  return Status::Error("device '" + device + "': use uio:/dev/uioN, shm:NAME, model or verilator");
}

Status openDeviceLink(const std::string& device, std::unique_ptr<DeviceLink>* link) {
  const Status name = checkDeviceName(device);
  if (!name.ok()) return name;
  if (device.rfind("uio:", 0) == 0) return MmapLink::openUio(device.substr(4), link);
  if (device.rfind("shm:", 0) == 0) return MmapLink::openShm(device.substr(4), link);
  FaultInjection faults;
  CameraFeedSettings cameras;
  CoreKind core = CoreKind::kModel;
  isInProcess(device, &core);
  parseModelSpecs(device, &faults, &cameras);
  std::unique_ptr<ModelLink> model(new ModelLink(faults, core));
  const Status s = model->powerUp(cameras);
  if (!s.ok()) return Status::Error("device " + device + ": " + s.message());
  *link = std::move(model);
  return Status::Ok();
}

}  // namespace fpga
}  // namespace embedded_stereo
