// The FPGA offload in the benchmark: the frame rate the M6 hardware would reach (the timing
// model of docs/fpga_interface.md), next to the CPU backend measured here, and the host-side
// cost of an FPGA frame (packing and uploading the bands, the wait, reading back, checking
// and converting the results), measured as the CPU time of the calling thread while
// fpga_emulator (another process) plays the device over shared memory.
#include "fpga_offload.h"

#include <algorithm>
#include <chrono>
#include <csignal>
#include <cstdlib>
#include <cstdio>
#include <ctime>
#include <string>
#include <thread>
#include <vector>

#include <opencv2/imgcodecs.hpp>

#include <sys/wait.h>
#include <unistd.h>

#include "embedded_stereo/backends/cpu_backend.h"
#include "embedded_stereo/backends/fpga_backend.h"
#include "embedded_stereo/hw/fpga_interface.h"
#include "../src/backends/fpga/fpga_camera.h"
#include "../src/backends/fpga/fpga_camera_stereo.h"
#include "../src/backends/fpga/fpga_driver.h"
#include "../src/backends/fpga/pixel_words.h"
#include "../src/backends/fpga/sad_core_model.h"
#include "../src/backends/fpga/timing_model.h"
#include "../src/backends/fpga/verilated_sad_core.h"

namespace embedded_stereo {
namespace {

double threadCpuMs() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return t.tv_sec * 1e3 + t.tv_nsec * 1e-6;
}

double wallMs() {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

double median(std::vector<double> v) {
  std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
  return v[v.size() / 2];
}

std::string statusValue(const BackendStatus& s, const std::string& key) {
  for (const auto& kv : s.values)
    if (kv.first == key) return kv.second;
  return "?";
}

// fpga_emulator beside this executable, serving shm:NAME until stopped; or the program that
// EMBEDDED_STEREO_FPGA_EMULATOR_COMMAND names (scripts/run_arm64.sh: a script that starts the
// aarch64 fpga_emulator through qemu, as a program under qemu-user cannot start it itself).
class Emulator {
 public:
  // `extra`: more of fpga_emulator's options (its cameras).
  explicit Emulator(const std::string& name, const std::vector<std::string>& extra = {}) {
    char self[4096];
    const ssize_t n = ::readlink("/proc/self/exe", self, sizeof(self) - 1);
    std::string dir = n > 0 ? std::string(self, n) : "";
    dir = dir.substr(0, dir.find_last_of('/'));
    const char* command = std::getenv("EMBEDDED_STEREO_FPGA_EMULATOR_COMMAND");
    const std::string path = command && *command ? std::string(command) : dir + "/fpga_emulator";
    const std::string device = "shm:" + name;
    std::fflush(stdout);  // the child must not print what this process has buffered
    pid_ = ::fork();
    if (pid_ == 0) {
      std::freopen("/dev/null", "w", stdout);
      std::vector<const char*> args = {path.c_str(), "--device", device.c_str()};
      for (const std::string& a : extra) args.push_back(a.c_str());
      args.push_back(nullptr);
      ::execv(path.c_str(), const_cast<char* const*>(args.data()));
      ::_exit(127);
    }
    for (int i = 0; i < 300 && ::access(("/dev/shm/" + name + ".irq").c_str(), F_OK) != 0; ++i)
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  ~Emulator() {
    if (pid_ > 0) {
      ::kill(pid_, SIGTERM);
      ::waitpid(pid_, nullptr, 0);
    }
  }

 private:
  pid_t pid_ = -1;
};

// One frame of the compact mode on the modern part (hw/registers.yaml's second part: the same
// RTL with more lanes), its bands run through that configuration under Verilator as the driver
// would run them; their words checked against the device model's. The logic cycles from the
// RTL and from the timing model with those lanes; `frames`: the bands matched where a camera
// pair lies (planBandsInPlace() below `core_sram_words`), else uploaded.
struct ModernFrame {
  uint64_t rtl_cycles = 0, model_cycles = 0, upload_bus_words = 0;
  // With `frames`: the bus words the overlap hides behind the next band's run, by the RTL's
  // cycles and by the model's.
  uint64_t rtl_hidden = 0, model_hidden = 0;
  bool same_words = true;
  // The frame rate with `cycles` and `bus_words`, `hidden` of them beside the next band.
  static double fps(uint64_t cycles, uint64_t bus_words, uint64_t hidden = 0) {
    fpga::FrameReport report;
    report.cycles = cycles;
    report.bus_words = bus_words;
    report.hidden_bus_words = hidden;
    return 1.0 / report.modelledSeconds();
  }
};
ModernFrame modernPartFrame(const cv::Mat& left, const cv::Mat& right, const MatcherOptions& o,
                            const ConfidenceOptions& checks, const fpga::FramePair* frames = nullptr,
                            uint32_t core_sram_words = fpga::kSramWords) {
  using namespace fpga;
  ModernFrame f;
  std::vector<uint16_t> rtl_sram(kSramWords, 0), model_sram(kSramWords, 0);
  ModernVerilatedSadCore core(rtl_sram.data());
  core.powerUp();
  SadCoreScratch scratch;
  const int W = left.cols;
  const bool sobel = o.prefilter == Prefilter::kSobelX;
  const std::vector<Band> bands =
      frames ? planBandsInPlace(W, left.rows, o.window_size, sobel, result::kCompactWords, core_sram_words, true)
             : planBands(W, left.rows, o.window_size, sobel, result::kCompactWords);
  std::vector<uint64_t> read_words, rtl_cycles, model_cycles;
  for (const Band& band : bands) {
    const CompactChecks compact = compactChecksOf(checks);
    const BandRegisters b = bandRegisters(band, W, o, &compact, frames);
    for (int i = 0; i < band.input_rows; ++i) {
      packRow(left.ptr<uint8_t>(band.input_first + i), W, rtl_sram.data() + b.left_base + i * b.stride);
      packRow(right.ptr<uint8_t>(band.input_first + i), W, rtl_sram.data() + b.right_base + i * b.stride);
    }
    model_sram = rtl_sram;
    for (const BandRegisters::RegisterValue& r : b.registerValues()) core.busWrite(r.first, r.second);
    core.busWrite(reg::CONTROL, bits::CONTROL_START);
    rtl_cycles.push_back(core.runWhileBusy(uint64_t(1) << 32));
    f.rtl_cycles += rtl_cycles.back();
    runSadCore(b, model_sram.data(), &scratch);
    f.same_words = f.same_words && std::equal(rtl_sram.begin() + b.result_base,
                                              rtl_sram.begin() + b.result_base + b.resultWords(),
                                              model_sram.begin() + b.result_base);
    const RunTiming modelled = runTiming(b, kParts[1].lanes, frames == nullptr);
    f.model_cycles += modelled.cycles;
    f.upload_bus_words += modelled.bus_words;
    model_cycles.push_back(modelled.cycles);
    read_words.push_back(b.resultWords());
  }
  if (frames) {
    f.rtl_hidden = hiddenBusWords(read_words, rtl_cycles);
    f.model_hidden = hiddenBusWords(read_words, model_cycles);
  }
  return f;
}

// The grey images of a case as the cameras' files (one pair, looped) in a folder of their own.
class CameraFiles {
 public:
  CameraFiles(const cv::Mat& left, const cv::Mat& right)
      : dir_("/tmp/embedded_stereo_benchmark_cameras_" + std::to_string(::getpid())) {
    std::system(("mkdir -p " + dir_).c_str());
    cv::imwrite(dir_ + "/left.png", left);
    cv::imwrite(dir_ + "/right.png", right);
  }
  ~CameraFiles() { std::system(("rm -rf " + dir_).c_str()); }
  std::string left() const { return dir_ + "/left.png"; }
  std::string right() const { return dir_ + "/right.png"; }

 private:
  std::string dir_;
};

// The compact mode with the cameras on the FPGA: the case's images as both cameras' frames,
// each pair matched where it lies (FpgaCameraStereo: nothing uploaded, the images not read),
// on fpga_emulator over shm (the host's CPU time of next(), medians; the device time from the
// timing model) and once through the RTL core under Verilator (its cycles); the modern part's
// cycles for the same bands, with the same bus traffic.
void printCameraLines(const FpgaCase& c, const cv::Mat& left, const cv::Mat& right, const MatcherOptions& o,
                      const ConfidenceOptions& checks, int repeat, double one_ms) {
  const CameraFiles files(left, right);
  const std::string name = "embedded_stereo_benchmark_cameras_" + std::to_string(::getpid());
  Emulator emulator(name, {"--camera-left", files.left(), "--camera-right", files.right(), "--camera-rate", "50"});
  fpga::CameraStereoSettings settings;
  settings.device = "shm:" + name;
  settings.width = c.width;
  settings.height = c.height;
  settings.device_timeout = 10;
  fpga::FpgaCameraStereo stereo;
  Status s = stereo.open(settings, o, checks);
  std::vector<double> host, verify;
  fpga::CameraStereoFrame frame;
  for (int i = 0; i < repeat + 2 && s.ok(); ++i) {
    const double t0 = threadCpuMs();
    s = stereo.next(5.0, false, &frame);
    if (s.ok() && frame.producer != "fpga (compact, in place)") s = Status::Error("not from the device: " + frame.producer);
    if (i < 2) continue;
    host.push_back(threadCpuMs() - t0);
    verify.push_back(frame.verify_cpu_ms);
  }
  const fpga::FrameReport device = frame.report;
  const uint32_t core_sram = stereo.camera().layout().base;
  stereo.close();
  fpga::CameraStereoFrame rtl_frame;
  fpga::FpgaCameraStereo rtl;
  settings.device = "verilator:camera-left:" + files.left() + ",camera-right:" + files.right();
  settings.device_timeout = 60;
  if (s.ok()) s = rtl.open(settings, o, checks);
  if (s.ok()) s = rtl.next(60.0, false, &rtl_frame);
  if (s.ok() && rtl_frame.producer != "fpga (compact, in place)") s = Status::Error("the RTL frame: " + rtl_frame.producer);
  if (!s.ok()) {
    std::printf("  %-28s | cameras on the FPGA failed: %s\n", c.label, s.message().c_str());
    return;
  }
  const double host_ms = median(host);
  const double modelled = 1.0 / device.modelledSeconds(), measured = 1.0 / rtl_frame.report.modelledSeconds();
  std::printf("  %-28s | %9.2f %5.2f ms %5.2f ms | cameras on the FPGA: nothing uploaded, %d bands, %.2f ms of the "
              "bus beside the next band; host %.2f ms, %.1f%% of cpu 1t, of it the sample %.2f ms (RTL %.2f fps)\n",
              "  compact, cameras", modelled, device.cycles / fpga::timing::kLogicClockHz * 1e3,
              device.bus_words * fpga::timing::kCpuBusWordSeconds * 1e3, device.bands,
              device.hidden_bus_words * fpga::timing::kCpuBusWordSeconds * 1e3, host_ms, 100.0 * host_ms / one_ms,
              median(verify), measured);
  std::printf("fpga_fps: %dx%d/%d/%dx%d compact cameras modelled=%.2f rtl=%.2f host_ms=%.3f part=xc3s500e\n", c.width,
              c.height, c.disparity_range, c.window_size, c.window_size, modelled, measured, host_ms);
  fpga::FramePair frames = fpga::CameraLayout::of(c.width, c.height).pair(0);
  // The same bands on the modern part: the same bus words, the overlap hiding as many as its
  // (shorter) runs allow.
  const ModernFrame modern = modernPartFrame(left, right, o, checks, &frames, core_sram);
  const double modern_fps = ModernFrame::fps(modern.model_cycles, device.bus_words, modern.model_hidden),
               modern_rtl_fps = ModernFrame::fps(modern.rtl_cycles, device.bus_words, modern.rtl_hidden);
  std::printf("  %-28s | %9.2f fps with %d lanes (RTL %.2f)%s\n", "  compact, cameras, modern", modern_fps,
              fpga::kParts[1].lanes, modern_rtl_fps, modern.same_words ? "" : ": RTL WORDS DIFFER FROM THE MODEL");
  std::printf("fpga_fps: %dx%d/%d/%dx%d compact cameras modelled=%.2f rtl=%.2f host_ms=%.3f part=%s\n", c.width,
              c.height, c.disparity_range, c.window_size, c.window_size, modern_fps, modern_rtl_fps, host_ms,
              fpga::kParts[1].name);
}

}  // namespace

void runFpgaOffload(const std::vector<FpgaCase>& cases, int repeat,
                    const std::function<void(int, int, cv::Mat*, cv::Mat*)>& make_pair) {
  const std::string name = "embedded_stereo_benchmark_" + std::to_string(::getpid());
  Emulator emulator(name);
  std::printf("\nFPGA offload (hw/registers.yaml: %d disparities a cycle at 50 MHz, SRAM 80 MHz, "
              "16-bit CPU bus 37 ns a word). Host: CPU time of the calling thread per frame, the FPGA "
              "backend over shm\n(fpga_emulator, another process) and the CPU backend on one thread, "
              "frames alternating, medians. FPGA host: the whole compute(); driving: all of it but the "
              "conversion\nof the results to MatchingEvidence (upload, registers, wait, read-back "
              "through the checksum); %% of the CPU backend's one-thread matching time; verify: the sample\n"
              "of pixels recomputed on the host (verify_pixels, part of the host's time):\n",
              fpga::limits::kParallelDisparities);
  std::printf("  %-28s | %9s %8s %8s | %9s %9s | %9s %6s | %8s %6s | %8s %8s\n", "case", "hw fps", "device", "bus",
              "cpu 1t", "cpu all", "fpga host", "%", "driving", "%", "convert", "verify");
  for (const FpgaCase& c : cases) {
    cv::Mat left, right;
    make_pair(c.width, c.height, &left, &right);
    MatcherOptions o;
    o.window_size = c.window_size;
    o.disparity_range = c.disparity_range;
    o.prefilter = c.defaults ? Prefilter::kSobelX : Prefilter::kNone;
    o.subpixel = c.defaults ? Subpixel::kEquiangular : Subpixel::kOff;
    FpgaBackend fpga;
    Status s = fpga.initialize({{"device", "shm:" + name}, {"fallback", "none"}, {"device_timeout", "10"}});
    if (s.ok()) s = fpga.configure(o);
    CpuBackend cpu, cpu_all;
    o.threads = 1;
    if (s.ok()) s = cpu.configure(o);
    o.threads = 0;
    if (s.ok()) s = cpu_all.configure(o);
    MatchingEvidence fpga_evidence, cpu_evidence;
    std::vector<double> host, driving, convert, verify, one, all;
    for (int i = 0; i < repeat + 2 && s.ok(); ++i) {
      double t0 = threadCpuMs();
      s = fpga.compute(left, right, &fpga_evidence);
      const double fpga_ms = threadCpuMs() - t0;
      if (s.ok() && fpga_evidence.backend != "fpga") s = Status::Error("a frame was not from the device");
      const BackendStatus status = fpga.status();
      t0 = threadCpuMs();
      cpu.compute(left, right, &cpu_evidence);
      const double one_ms = threadCpuMs() - t0;
      const double w0 = wallMs();
      cpu_all.compute(left, right, &cpu_evidence);
      const double all_ms = wallMs() - w0;
      if (i < 2) continue;  // warm-up
      const double convert_ms = std::atof(statusValue(status, "of it converting them to evidence (ms)").c_str());
      host.push_back(fpga_ms);
      driving.push_back(fpga_ms - convert_ms);
      convert.push_back(convert_ms);
      verify.push_back(std::atof(statusValue(status, "host CPU verifying the sample (ms)").c_str()));
      one.push_back(one_ms);
      all.push_back(all_ms);
    }
    if (!s.ok()) {
      std::printf("  %-28s | fpga failed: %s\n", c.label, s.message().c_str());
      continue;
    }
    const BackendStatus status = fpga.status();
    const double host_ms = median(host), one_ms = median(one), driving_ms = median(driving);
    std::printf("  %-28s | %9s %5s ms %5s ms | %6.2f ms %6.2f ms | %6.2f ms %5.1f%% | %5.2f ms %5.1f%% | %5.2f ms %5.2f ms\n",
                c.label, statusValue(status, "modelled hardware frame rate (Hz)").c_str(),
                statusValue(status, "modelled device time (ms)").c_str(),
                statusValue(status, "modelled CPU bus time (ms)").c_str(), one_ms, median(all), host_ms,
                100.0 * host_ms / one_ms, driving_ms, 100.0 * driving_ms / one_ms, median(convert), median(verify));
    // The same frame once through the RTL core under Verilator: its own cycle count (CYCLES).
    FpgaBackend rtl;
    s = rtl.initialize({{"device", "verilator"}, {"fallback", "none"}, {"device_timeout", "60"}});
    if (s.ok()) s = rtl.configure(o);
    if (s.ok()) s = rtl.compute(left, right, &fpga_evidence);
    if (s.ok() && fpga_evidence.backend != "fpga") s = Status::Error("the frame was not from the device");
    const BackendStatus measured = rtl.status();
    std::printf("  %-28s | %9s %5s ms %5s ms | the RTL core's measured cycles (Verilator)%s\n", "  RTL",
                s.ok() ? statusValue(measured, "modelled hardware frame rate (Hz)").c_str() : "-",
                s.ok() ? statusValue(measured, "modelled device time (ms)").c_str() : "-",
                s.ok() ? statusValue(measured, "modelled CPU bus time (ms)").c_str() : "-",
                s.ok() ? "" : (": failed: " + s.message()).c_str());
    // The line the checks read (keep its format): images uploaded over the bus, the full
    // evidence read back, the S3E500 configuration of hw/registers.yaml.
    std::printf("fpga_fps: %dx%d/%d/%dx%d evidence upload modelled=%s rtl=%s host_ms=%.3f part=xc3s500e\n", c.width,
                c.height, c.disparity_range, c.window_size, c.window_size,
                statusValue(status, "modelled hardware frame rate (Hz)").c_str(),
                s.ok() ? statusValue(measured, "modelled hardware frame rate (Hz)").c_str() : "0", host_ms);
    // The compact mode: the defaults' checks on the device (left-right and uniqueness; the
    // case's prefilter and subpixel), one word a pixel back; host CPU of the whole
    // computeCompact(), the sample included.
    const ConfidenceOptions checks;
    FpgaBackend compact;
    Status cs = compact.initialize({{"device", "shm:" + name}, {"fallback", "none"}, {"device_timeout", "10"}});
    if (cs.ok()) cs = compact.configure(o);
    std::vector<double> compact_host;
    cv::Mat compact_disparity;
    std::string producer;
    for (int i = 0; i < repeat + 2 && cs.ok(); ++i) {
      const double t0 = threadCpuMs();
      cs = compact.computeCompact(left, right, checks, &compact_disparity, &producer);
      if (i >= 2) compact_host.push_back(threadCpuMs() - t0);
    }
    FpgaBackend compact_rtl;
    if (cs.ok()) cs = compact_rtl.initialize({{"device", "verilator"}, {"fallback", "none"}, {"device_timeout", "60"}});
    if (cs.ok()) cs = compact_rtl.configure(o);
    if (cs.ok()) cs = compact_rtl.computeCompact(left, right, checks, &compact_disparity, &producer);
    if (!cs.ok()) {
      std::printf("  %-28s | compact mode failed: %s\n", c.label, cs.message().c_str());
      continue;
    }
    const double compact_ms = median(compact_host);
    std::printf("  %-28s | %9s %5s ms %5s ms | compact: one word a pixel; host %.2f ms, %.1f%% of cpu 1t\n",
                "  compact, defaults' checks", statusValue(compact.status(), "modelled hardware frame rate (Hz)").c_str(),
                statusValue(compact.status(), "modelled device time (ms)").c_str(),
                statusValue(compact.status(), "modelled CPU bus time (ms)").c_str(), compact_ms,
                100.0 * compact_ms / one_ms);
    std::printf("fpga_fps: %dx%d/%d/%dx%d compact upload modelled=%s rtl=%s host_ms=%.3f part=xc3s500e\n", c.width,
                c.height, c.disparity_range, c.window_size, c.window_size,
                statusValue(compact.status(), "modelled hardware frame rate (Hz)").c_str(),
                statusValue(compact_rtl.status(), "modelled hardware frame rate (Hz)").c_str(), compact_ms);
    // The same frame on the modern part's configuration (the host's work is the same).
    const ModernFrame modern = modernPartFrame(left, right, o, checks);
    const double modern_fps = ModernFrame::fps(modern.model_cycles, modern.upload_bus_words),
                 modern_rtl_fps = ModernFrame::fps(modern.rtl_cycles, modern.upload_bus_words);
    std::printf("  %-28s | %9.2f fps with %d lanes (RTL %.2f)%s\n", "  compact, modern part", modern_fps,
                fpga::kParts[1].lanes, modern_rtl_fps, modern.same_words ? "" : ": RTL WORDS DIFFER FROM THE MODEL");
    std::printf("fpga_fps: %dx%d/%d/%dx%d compact upload modelled=%.2f rtl=%.2f host_ms=%.3f part=%s\n", c.width,
                c.height, c.disparity_range, c.window_size, c.window_size, modern_fps, modern_rtl_fps,
                compact_ms, fpga::kParts[1].name);
    printCameraLines(c, left, right, o, checks, repeat, one_ms);
  }
}

}  // namespace embedded_stereo
