// A real fpga_emulator process serving shm:NAME for a test (started with arguments, stopped
// with a signal, its files removed), as the FPGA camera and fault tests use it.
#pragma once

#include <chrono>
#include <csignal>
#include <cstdio>
#include <string>
#include <thread>
#include <vector>

#include <sys/wait.h>
#include <unistd.h>

#include "../../src/backends/fpga/device_link.h"

namespace embedded_stereo {
namespace testing_support {

class FpgaEmulatorProcess {
 public:
  explicit FpgaEmulatorProcess(const std::string& tag)
      : name_("embedded_stereo_" + tag + "_" + std::to_string(::getpid())) {}
  ~FpgaEmulatorProcess() {
    stop();
    for (const std::string& p : {fpga::shmPath(name_), fpga::shmKickPath(name_), fpga::shmIrqPath(name_),
                                 fpga::shmCameraIrqPath(name_)}) {
      std::remove(p.c_str());
    }
  }
  // Starts it with `arguments` after --device; true once it serves (its FIFOs exist).
  bool start(const std::vector<std::string>& arguments = {}) {
    std::vector<std::string> args = {EMBEDDED_STEREO_FPGA_EMULATOR, "--device", device()};
    args.insert(args.end(), arguments.begin(), arguments.end());
    for (const std::string& p : {fpga::shmPath(name_), fpga::shmCameraIrqPath(name_)}) std::remove(p.c_str());
    pid_ = ::fork();
    if (pid_ == 0) {
      std::vector<char*> argv;
      for (std::string& a : args) argv.push_back(&a[0]);
      argv.push_back(nullptr);
      ::execv(argv[0], argv.data());
      ::_exit(127);
    }
    for (int i = 0; i < 300; ++i) {
      if (::access(fpga::shmCameraIrqPath(name_).c_str(), F_OK) == 0) {
        std::this_thread::sleep_for(std::chrono::milliseconds(50));  // past its power-up
        return true;
      }
      int status = 0;
      if (::waitpid(pid_, &status, WNOHANG) == pid_) {
        pid_ = -1;
        return false;  // it ended: bad arguments
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    return false;
  }
  void stop(int signal = SIGTERM) {
    if (pid_ <= 0) return;
    ::kill(pid_, signal);
    int status = 0;
    ::waitpid(pid_, &status, 0);
    pid_ = -1;
  }
  // Waits for it to end on its own; false if it was not running. `status` as waitpid gives it.
  bool waitForExit(int* status) {
    if (pid_ <= 0) return false;
    const bool ended = ::waitpid(pid_, status, 0) == pid_;
    pid_ = -1;
    return ended;
  }
  std::string device() const { return "shm:" + name_; }

 private:
  std::string name_;
  pid_t pid_ = -1;
};

}  // namespace testing_support
}  // namespace embedded_stereo
