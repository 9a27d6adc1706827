// Speed of our SAD matcher against OpenCV's StereoBM in the same process (issue 2 benchmark),
// the cost of the confidence filter relative to matching, affine rectification against the
// full remap of calibrated rectification, and the FPGA offload (modelled hardware frame rate,
// host-side cost; fpga_offload.cpp), and census / semi-global matching against OpenCV's
// StereoSGBM-3way. Not a test: it prints tables.
//
//   stereo_benchmark [--repeat N] [--matching-only | --fpga-only | --rectification-only |
//                     --semi-global-only]
//   (N timed frames per measurement, default 15)
//
// Ours: CpuBackend, prefilter none, subpixel off, no checks: plain winner-take-all SAD, which
// still produces the whole evidence (best and second-best cost and disparity, right-view
// disparity). StereoBM: same window and range, texture 0, uniqueness 0, speckle 0,
// disp12MaxDiff -1. StereoBM cannot run without a prefilter; it uses its cheapest, x-Sobel
// (cap 31, one pass over the image), so the ratio compares the matching work.
// Each single-thread case runs with every SAD kernel this CPU has (SadMatcher::forceSimd):
// the automatic choice (AVX2 on x86-64 with AVX2), then the others, among them "baseline",
// the 128-bit universal-intrinsics build, the vector width of NEON: its row is what the
// 128-bit path costs against StereoBM on the same machine (StereoBM's own loops are 128-bit
// universal intrinsics too). The "kernel" column says which kernel ran. Time aarch64 on the
// hardware itself, never under an emulator (qemu is not a timer).
// Images: Debian's Aloe pair (opencv-doc) resized to each size, else random texture.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <functional>
#include <string>
#include <vector>

#include <opencv2/calib3d.hpp>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "embedded_stereo/backends/cpu_backend.h"
#include "embedded_stereo/core/confidence_filter.h"
#include "embedded_stereo/core/rectification/affine_rectifier.h"
#include "embedded_stereo/core/sad_matcher.h"
#include "fpga_offload.h"

namespace embedded_stereo {
namespace {

struct BenchmarkCase {
  int width, height, disparity_range, window_size;
};

struct StereoPair {
  cv::Mat left, right;  // CV_8UC1
  std::string source;
};

// Aloe resized to the size (real texture and disparities), or a random texture shifted by a
// few pixels when opencv-doc is not installed.
StereoPair makePair(int width, int height) {
  const std::string dir = "/usr/share/doc/opencv-doc/examples/data/";
  StereoPair pair;
  const cv::Mat left = cv::imread(dir + "aloeL.jpg", cv::IMREAD_GRAYSCALE);
  const cv::Mat right = cv::imread(dir + "aloeR.jpg", cv::IMREAD_GRAYSCALE);
  if (!left.empty() && !right.empty()) {
    cv::resize(left, pair.left, cv::Size(width, height), 0, 0, cv::INTER_AREA);
    cv::resize(right, pair.right, cv::Size(width, height), 0, 0, cv::INTER_AREA);
    pair.source = "aloe resized";
    return pair;
  }
  cv::Mat noise(height, width + 16, CV_8UC1);
  cv::RNG(1).fill(noise, cv::RNG::UNIFORM, 0, 256);
  cv::GaussianBlur(noise, noise, cv::Size(3, 3), 0.8);
  pair.left = noise(cv::Rect(16, 0, width, height)).clone();
  pair.right = noise(cv::Rect(0, 0, width, height)).clone();
  pair.source = "random texture";
  return pair;
}

// Median wall time and median process CPU time of `frame`, milliseconds, after two warm-up
// calls. On a loaded machine the single-thread CPU time is the steadier measure of the work.
struct FrameTime {
  double wall_ms;
  double cpu_ms;
};

double cpuMilliseconds(clockid_t clock) {
  timespec t{};
  clock_gettime(clock, &t);
  return t.tv_sec * 1e3 + t.tv_nsec * 1e-6;
}

double median(std::vector<double> v) {
  std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
  return v[v.size() / 2];
}

// `cpu_clock`: CLOCK_PROCESS_CPUTIME_ID (all threads) or CLOCK_THREAD_CPUTIME_ID.
FrameTime timeFrames(int repeat, const std::function<void()>& frame,
                     clockid_t cpu_clock = CLOCK_PROCESS_CPUTIME_ID) {
  frame();
  frame();
  std::vector<double> wall, cpu;
  for (int i = 0; i < repeat; ++i) {
    const double c0 = cpuMilliseconds(cpu_clock);
    const auto t0 = std::chrono::steady_clock::now();
    frame();
    const auto t1 = std::chrono::steady_clock::now();
    cpu.push_back(cpuMilliseconds(cpu_clock) - c0);
    wall.push_back(std::chrono::duration<double, std::milli>(t1 - t0).count());
  }
  return {median(wall), median(cpu)};
}

// Single-thread work of `frame`: median CPU time of the calling thread, milliseconds. (Not
// process CPU time: OpenCV's pool threads, left from the all-threads cases, would add their
// idle spinning to it.)
double medianCpuMilliseconds(int repeat, const std::function<void()>& frame) {
  return timeFrames(repeat, frame, CLOCK_THREAD_CPUTIME_ID).cpu_ms;
}

void check(const Status& s, const char* what) {
  if (s.ok()) return;
  std::fprintf(stderr, "%s failed: %s\n", what, s.message().c_str());
  std::exit(1);
}

MatcherOptions rawMatcherOptions(const BenchmarkCase& c, int threads) {
  MatcherOptions o;
  o.window_size = c.window_size;
  o.min_disparity = 0;
  o.disparity_range = c.disparity_range;
  o.prefilter = Prefilter::kNone;
  o.subpixel = Subpixel::kOff;
  o.threads = threads;
  return o;
}

cv::Ptr<cv::StereoBM> matchingOnlyStereoBm(const BenchmarkCase& c) {
  cv::Ptr<cv::StereoBM> bm = cv::StereoBM::create(c.disparity_range, c.window_size);
  bm->setPreFilterType(cv::StereoBM::PREFILTER_XSOBEL);
  bm->setPreFilterCap(31);
  bm->setMinDisparity(0);
  bm->setTextureThreshold(0);
  bm->setUniquenessRatio(0);
  bm->setSpeckleWindowSize(0);
  bm->setSpeckleRange(0);
  bm->setDisp12MaxDiff(-1);
  return bm;
}

// Times ours and StereoBM alternately (ours, BM, ours, BM) so that load on a shared machine
// hits both alike; each result is the smaller median of its two rounds. `kernel`: the SAD
// kernel to force ("" = the automatic choice); restored afterwards. Returns the process-CPU
// ratio StereoBM / ours.
double runMatchingCase(const BenchmarkCase& c, bool single_thread, int repeat, const std::string& kernel = "") {
  cv::setNumThreads(single_thread ? 1 : -1);  // -1: OpenCV's default (all cores)
  check(SadMatcher::forceSimd(kernel), "forceSimd");
  const StereoPair pair = makePair(c.width, c.height);
  CpuBackend backend;
  check(backend.configure(rawMatcherOptions(c, single_thread ? 1 : 0)), "configure");
  MatchingEvidence evidence;
  const cv::Ptr<cv::StereoBM> bm = matchingOnlyStereoBm(c);
  cv::Mat bm_disparity;
  auto ours = [&] { check(backend.compute(pair.left, pair.right, &evidence), "compute"); };
  auto stereo_bm = [&] { bm->compute(pair.left, pair.right, bm_disparity); };
  FrameTime ours_t{1e30, 1e30}, bm_t{1e30, 1e30};
  for (int round = 0; round < 2; ++round) {
    const FrameTime o = timeFrames(repeat, ours), b = timeFrames(repeat, stereo_bm);
    ours_t = {std::min(ours_t.wall_ms, o.wall_ms), std::min(ours_t.cpu_ms, o.cpu_ms)};
    bm_t = {std::min(bm_t.wall_ms, b.wall_ms), std::min(bm_t.cpu_ms, b.cpu_ms)};
  }
  const std::string size = std::to_string(c.width) + "x" + std::to_string(c.height);
  std::printf("%-9s %5d %4dx%-2d %-7s %-8s | %8.2f %8.2f %6.2f | %8.2f %8.2f %6.2f\n", size.c_str(),
              c.disparity_range, c.window_size, c.window_size, single_thread ? "1" : "all",
              SadMatcher::simdName(), ours_t.wall_ms, bm_t.wall_ms, bm_t.wall_ms / ours_t.wall_ms,
              ours_t.cpu_ms, bm_t.cpu_ms, bm_t.cpu_ms / ours_t.cpu_ms);
  check(SadMatcher::forceSimd(""), "forceSimd");
  return bm_t.cpu_ms / ours_t.cpu_ms;
}

// Census costs and semi-global aggregation (issue 11) against OpenCV's StereoSGBM in MODE_SGBM_3WAY
// (the evaluation anchor's settings: block 5, P1 8 * 25, P2 32 * 25, uniqueness 10,
// disp12MaxDiff 1; speckle filtering off, as ours does none while matching) at 640x480 with
// 64 disparities on one thread, and each variant's cost relative to our SAD block matcher
// (9x9, the matching table's case). Alternate rounds as runMatchingCase; thread CPU time.
void runSemiGlobalCases(int repeat) {
  cv::setNumThreads(1);
  const BenchmarkCase c{640, 480, 64, 9};
  const StereoPair pair = makePair(c.width, c.height);
  cv::Ptr<cv::StereoSGBM> sgbm = cv::StereoSGBM::create(0, c.disparity_range, 5, 8 * 25, 32 * 25, 1,
                                                        63, 10, 0, 0, cv::StereoSGBM::MODE_SGBM_3WAY);
  cv::Mat sgbm_disparity;
  auto run_sgbm = [&] { sgbm->compute(pair.left, pair.right, sgbm_disparity); };
  CpuBackend sad;
  check(sad.configure(rawMatcherOptions(c, 1)), "configure");
  MatchingEvidence evidence;
  auto run_sad = [&] { check(sad.compute(pair.left, pair.right, &evidence), "compute"); };
  struct Variant {
    const char* name;
    MatchingCost cost;
    Aggregation aggregation;
    int window, census_width, census_height;
  };
  const Variant variants[] = {
      {"census 9x7, 4 paths", MatchingCost::kCensus, Aggregation::kSgm4, 1, 9, 7},
      {"census 5x5, 4 paths", MatchingCost::kCensus, Aggregation::kSgm4, 1, 5, 5},
      {"census 9x7, 8 paths", MatchingCost::kCensus, Aggregation::kSgm8, 1, 9, 7},
      {"census+SAD 9x7, 8 paths", MatchingCost::kCensusSad, Aggregation::kSgm8, 1, 9, 7},
      {"census 9x7, window 9", MatchingCost::kCensus, Aggregation::kWindow, 9, 9, 7},
  };
  std::printf("\nCensus and semi-global, 640x480, 64 disparities, one thread (thread CPU ms per frame); "
              "SGBM-3way / ours >= 1.5 is the issue's target for 4 paths\n");
  std::printf("%-26s | %8s %8s %8s | %12s %10s\n", "ours", "ours", "SGBM-3w", "SAD 9x9",
              "SGBM / ours", "ours / SAD");
  for (const Variant& v : variants) {
    MatcherOptions o = rawMatcherOptions(c, 1);
    o.cost = v.cost;
    o.aggregation = v.aggregation;
    o.window_size = v.window;
    o.census_width = v.census_width;
    o.census_height = v.census_height;
    o.prefilter = v.cost == MatchingCost::kCensusSad ? Prefilter::kSobelX : Prefilter::kNone;
    o.prefilter_cap = 15;
    o.sgm_p1 = 8;
    o.sgm_p2 = 96;
    CpuBackend backend;
    check(backend.configure(o), "configure");
    auto run_ours = [&] { check(backend.compute(pair.left, pair.right, &evidence), "compute"); };
    double ours = 1e30, sgbm_ms = 1e30, sad_ms = 1e30;
    for (int round = 0; round < 2; ++round) {
      ours = std::min(ours, medianCpuMilliseconds(repeat, run_ours));
      sgbm_ms = std::min(sgbm_ms, medianCpuMilliseconds(repeat, run_sgbm));
      sad_ms = std::min(sad_ms, medianCpuMilliseconds(repeat, run_sad));
    }
    std::printf("%-26s | %8.2f %8.2f %8.2f | %12.2f %10.2f\n", v.name, ours, sgbm_ms, sad_ms,
                sgbm_ms / ours, ours / sad_ms);
  }
}

struct ConfidenceVariant {
  const char* name;
  ConfidenceOptions options;
};

// Each confidence method alone (parameters as the thesis or StereoBM users set them), then
// the defaults and combinations.
std::vector<ConfidenceVariant> confidenceVariants() {
  ConfidenceOptions none;
  none.left_right_check = false;
  none.uniqueness_check = false;
  std::vector<ConfidenceVariant> v{{"no check (output conversion)", none}};
  auto add = [&](const char* name, auto enable) {
    ConfidenceOptions o = none;
    enable(&o);
    v.push_back({name, o});
  };
  auto cost = [](ConfidenceOptions* o) {
    o->cost_threshold_check = true;
    o->cost_low = 2.6;
    o->cost_high = 15.3;
  };
  add("left-right consistency", [](ConfidenceOptions* o) { o->left_right_check = true; });
  add("uniqueness 0.15", [](ConfidenceOptions* o) { o->uniqueness_check = true; });
  add("minimum-SAD thresholds", cost);
  add("second-best distance", [](ConfidenceOptions* o) { o->second_best_check = true; });
  add("texture (std dev 2)", [](ConfidenceOptions* o) { o->texture_check = true; });
  add("multi-window (window - 2)", [](ConfidenceOptions* o) { o->multi_window_check = true; });
  add("speckle (100 px, 2 px)", [](ConfidenceOptions* o) { o->speckle_check = true; });
  v.push_back({"defaults (ConfidenceOptions{})", ConfidenceOptions{}});
  add("cheap: lr + uniq + SAD thr + 2nd", [&](ConfidenceOptions* o) {
    o->left_right_check = o->uniqueness_check = o->second_best_check = true;
    cost(o);
  });
  return v;
}

// Cost of each confidence method as a fraction of the raw matching time: the filter's time
// and, for methods that need an optional evidence plane, the extra matching time for it.
void runConfidenceCosts(const BenchmarkCase& c, int repeat) {
  cv::setNumThreads(1);
  const StereoPair pair = makePair(c.width, c.height);
  CpuBackend backend;
  MatchingEvidence evidence;
  auto match = [&] { check(backend.compute(pair.left, pair.right, &evidence), "compute"); };
  check(backend.configure(rawMatcherOptions(c, 1)), "configure");
  const double matching_ms = medianCpuMilliseconds(repeat, match);
  std::printf("\nconfidence cost, %dx%d/%d/%dx%d, single thread, CPU ms, raw matching %.2f ms:\n",
              c.width, c.height, c.disparity_range, c.window_size, c.window_size, matching_ms);
  std::printf("  %-34s %9s %8s | %14s\n", "method", "filter ms", "filter %", "evidence extra");
  for (const ConfidenceVariant& v : confidenceVariants()) {
    ConfidenceFilter filter;
    check(filter.setOptions(v.options), v.name);
    const EvidenceRequest request = filter.evidenceRequest();
    double extra_ms = 0.0;
    check(backend.configure(rawMatcherOptions(c, 1), request), "configure");
    if (request.small_window || request.texture) {
      extra_ms = medianCpuMilliseconds(repeat, match) - matching_ms;
    } else {
      match();
    }
    cv::Mat disparity, confidence;
    ConfidenceStatistics statistics;
    const double ms = medianCpuMilliseconds(repeat, [&] {
      check(filter.apply(evidence, &disparity, &confidence, &statistics), v.name);
    });
    std::printf("  %-34s %9.3f %7.1f%% | %+8.2f ms %4.0f%%\n", v.name, ms, 100.0 * ms / matching_ms,
                extra_ms, 100.0 * extra_ms / matching_ms);
  }
}

// Affine rectification (AffineRectifier: fixed-point maps, integer bilinear) against what
// calibrated mode does per frame (cv::remap, INTER_LINEAR, with the CV_16SC2 + CV_16UC1 maps of
// cv::initUndistortRectifyMap), on the same 640x480 mono8 right images. Alternated twice, the
// smaller median of each kept.
void runRectificationCosts(int repeat) {
  const cv::Size size(640, 480);
  const StereoPair pair = makePair(size.width, size.height);
  AffineCorrection correction;
  correction.roll_degrees = 1.5;
  correction.ty = 3.2;
  correction.tx = -2.7;
  AffineRectifier affine;
  check(affine.configure(correction, size), "affine configure");
  const cv::Matx33d k(500, 0, 319.5, 0, 500, 239.5, 0, 0, 1);
  const cv::Vec<double, 5> distortion(-0.2, 0.05, 0.001, -0.001, 0.0);
  cv::Matx33d r;
  cv::Rodrigues(cv::Vec3d(0.002, -0.003, 1.5 * CV_PI / 180.0), r);
  cv::Mat map1, map2;
  cv::initUndistortRectifyMap(k, distortion, r, k, size, CV_16SC2, map1, map2);
  cv::Mat affine_out, remap_out;
  auto run_affine = [&] { check(affine.apply(pair.right, &affine_out), "affine apply"); };
  auto run_remap = [&] { cv::remap(pair.right, remap_out, map1, map2, cv::INTER_LINEAR); };
  std::printf("\nrectification: affine vs calibrated remap, %dx%d mono8, ms per frame "
              "(ratio = remap / affine, >= 1: affine at least as fast)\n", size.width, size.height);
  std::printf("  %-7s | %9s %9s %6s | %s\n", "threads", "affine", "remap", "ratio", "");
  for (const bool single_thread : {true, false}) {
    cv::setNumThreads(single_thread ? 1 : -1);
    double a = 1e30, m = 1e30;
    for (int round = 0; round < 2; ++round) {
      if (single_thread) {
        a = std::min(a, medianCpuMilliseconds(repeat, run_affine));
        m = std::min(m, medianCpuMilliseconds(repeat, run_remap));
      } else {
        a = std::min(a, timeFrames(repeat, run_affine).wall_ms);
        m = std::min(m, timeFrames(repeat, run_remap).wall_ms);
      }
    }
    std::printf("  %-7s | %9.3f %9.3f %6.2f | %s\n", single_thread ? "1" : "all", a, m, m / a,
                single_thread ? "thread CPU time" : "wall time");
  }
  std::printf("  maps: affine 8 bytes/pixel (x, y in 1/256 px, int32), remap 6 (CV_16SC2 + CV_16UC1)\n");
}

}  // namespace
}  // namespace embedded_stereo

int main(int argc, char** argv) {
  using embedded_stereo::BenchmarkCase;
  int repeat = 15;
  bool fpga_only = false, rectification_only = false, semi_global_only = false, matching_only = false;
  for (int i = 1; i < argc; ++i) {
    if (std::strcmp(argv[i], "--repeat") == 0 && i + 1 < argc) {
      repeat = std::atoi(argv[++i]);
    } else if (std::strcmp(argv[i], "--matching-only") == 0) {
      matching_only = true;
    } else if (std::strcmp(argv[i], "--fpga-only") == 0) {
      fpga_only = true;
    } else if (std::strcmp(argv[i], "--rectification-only") == 0) {
      rectification_only = true;
    } else if (std::strcmp(argv[i], "--semi-global-only") == 0) {
      semi_global_only = true;
    } else {
      std::fprintf(stderr,
                   "usage: %s [--repeat N] [--matching-only | --fpga-only | --rectification-only | "
                   "--semi-global-only]\n",
                   argv[0]);
      return 2;
    }
  }
  if (repeat < 1) {
    std::fprintf(stderr, "--repeat must be >= 1\n");
    return 2;
  }
  if (rectification_only) {
    embedded_stereo::runRectificationCosts(repeat);
    return 0;
  }
  if (semi_global_only) {
    embedded_stereo::runSemiGlobalCases(repeat);
    return 0;
  }
  const std::vector<BenchmarkCase> cases{{352, 288, 32, 7}, {640, 480, 64, 9}, {1280, 720, 128, 9}};
  const embedded_stereo::StereoPair sample = embedded_stereo::makePair(64, 48);
  using embedded_stereo::SadMatcher;
  const std::string automatic = SadMatcher::simdName();
  const std::string baseline = SadMatcher::availableSimd().front();  // "baseline" or "neon": 128-bit
  std::vector<std::string> other_kernels;  // every other kernel this CPU runs, baseline among them
  for (const std::string& k : SadMatcher::availableSimd()) {
    if (k != automatic) other_kernels.push_back(k);
  }
  std::string kernel_list = automatic + " (automatic)";
  for (const std::string& k : other_kernels) kernel_list += ", " + k;
  std::printf("SAD kernel: %s; this CPU runs %s (baseline: 128-bit universal intrinsics, NEON's width); "
              "OpenCV %s, %d threads by default; images: %s; median of %d frames\n",
              automatic.c_str(), kernel_list.c_str(), CV_VERSION, cv::getNumberOfCPUs(),
              sample.source.c_str(), repeat);
  std::printf("times in ms per frame (wall, then process CPU); ratio = StereoBM / ours "
              "(>= 1: ours at least as fast); one thread: a row per SAD kernel\n\n");
  std::printf("%-9s %5s %7s %-7s %-8s | %8s %8s %6s | %8s %8s %6s\n", "size", "range", "window",
              "threads", "kernel", "ours", "BM", "ratio", "ours cpu", "BM cpu", "ratio");
  // The 128-bit kernel's ratio at 640x480/64/9x9 on one thread (the figure), < 0 if none ran.
  double baseline_ratio = -1.0;
  for (bool single_thread : {true, false}) {
    if (fpga_only) break;
    for (size_t i = 0; i < cases.size(); ++i) {
      const double r = embedded_stereo::runMatchingCase(cases[i], single_thread, repeat);
      if (single_thread && i == 1 && automatic == baseline) baseline_ratio = r;
      if (!single_thread) continue;
      for (const std::string& k : other_kernels) {
        const double rk = embedded_stereo::runMatchingCase(cases[i], true, repeat, k);
        if (i == 1 && k == baseline) baseline_ratio = rk;
      }
    }
  }
  if (!fpga_only && baseline_ratio > 0) {
    std::printf("\n128-bit (%s) kernel against StereoBM, 640x480/64/9x9, one thread: "
                "StereoBM / ours %.2f (process CPU; >= 1: at least as fast)\n", baseline.c_str(), baseline_ratio);
  }
  if (matching_only) return 0;
  if (!fpga_only) embedded_stereo::runConfidenceCosts(cases[1], repeat);
  if (!fpga_only) embedded_stereo::runRectificationCosts(repeat);
  if (!fpga_only) embedded_stereo::runSemiGlobalCases(repeat);
  embedded_stereo::runFpgaOffload(
      {{"352x288/32/7x7 plain SAD", 352, 288, 32, 7, false},
       {"640x480/64/9x9 plain SAD", 640, 480, 64, 9, false},
       {"640x480/64/9x9 defaults", 640, 480, 64, 9, true}},
      repeat, [](int width, int height, cv::Mat* left, cv::Mat* right) {
        const embedded_stereo::StereoPair pair = embedded_stereo::makePair(width, height);
        *left = pair.left;
        *right = pair.right;
      });
  return 0;
}
