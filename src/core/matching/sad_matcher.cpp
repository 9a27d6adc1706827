#include "embedded_stereo/core/sad_matcher.h"

#include <algorithm>
#include <limits>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "../simd/sad_kernel.h"

namespace embedded_stereo {
namespace {

[[maybe_unused]] bool cpuHasAvx2() {  // used where the AVX2 kernel is built (x86-64)
#if defined(EMBEDDED_STEREO_HAVE_AVX2_KERNEL) && (defined(__GNUC__) || defined(__clang__))
  return __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma");
#else
  return false;
#endif
}

// Kernels chosen for this CPU, or forced by SadMatcher::forceSimd().
const simd::KernelSet* g_forced_kernels = nullptr;

// The most capable kernel this CPU runs: AVX2 or the baseline build.
const simd::KernelSet& bestKernels() {
#ifdef EMBEDDED_STEREO_HAVE_AVX2_KERNEL
  static const bool avx2 = cpuHasAvx2() && cv::checkHardwareSupport(CV_CPU_AVX2);
  if (avx2) return simd::avx2Kernels();
#endif
  return simd::baselineKernels();
}

const simd::KernelSet& selectKernels() {
  return g_forced_kernels ? *g_forced_kernels : bestKernels();
}

int roundUp(int v, int m) { return (v + m - 1) / m * m; }

}  // namespace

// Buffers of one matching pass geometry, kept between frames of the same size and options.
struct SadMatcher::Workspace {
  // Geometry the buffers were made for.
  int width = 0, height = 0, type = -1, window = 0, min_disparity = 0, range = 0, stripes = 0;
  const simd::KernelSet* kernels = nullptr;
  bool wide = false;           // 16-bit pixels, uint32 costs
  int lane_bytes = 2, padded_range = 0, right_pad = 0, right_offset = 0, right_length = 0;
  cv::Mat left16, right16;     // 8-bit images widened for the uint32 kernel
  cv::Mat right_padded;
  std::vector<cv::Mat> stripe_memory;  // one block per stripe
  std::vector<simd::StripeBuffers> buffers;

  Status prepare(int w, int h, int t, int win, int dmin, int drange, int nstripes) {
    if (w == width && h == height && t == type && win == window && dmin == min_disparity &&
        drange == range && nstripes == stripes && kernels == &selectKernels()) {
      return Status::Ok();
    }
    width = w, height = h, type = t, window = win, min_disparity = dmin, range = drange;
    stripes = nstripes;
    kernels = &selectKernels();
    const int r = win / 2;
    // uint16 costs hold any 8-bit window up to 15x15 (225 * 255 < 65535).
    wide = !(t == CV_8UC1 && win * win * 255 < 0xFFFF);
    // A block is one pixel vector: two cost vectors.
    const int lanes = 2 * (wide ? kernels->lanes32 : kernels->lanes16);
    lane_bytes = wide ? 4 : 2;
    padded_range = roundUp(drange, lanes);
    const int dmax = dmin + drange - 1;
    right_pad = std::max(0, dmax);
    // Columns read: x_r in [-dmax, W - 1 - dmax + padded_range - 1], plus vector slack.
    const int padded_cols = w + right_pad + std::max(0, -dmax) + padded_range + lanes;
    right_padded.create(h, padded_cols, wide ? CV_16UC1 : CV_8UC1);
    right_padded.setTo(0);
    right_offset = std::max(0, dmax - r);
    right_length = roundUp(w + padded_range + std::abs(dmax) + right_offset + lanes, lanes);
    const size_t bytes = (2 * (static_cast<size_t>(w + 1) * padded_range + padded_range) +
                          2 * static_cast<size_t>(right_length)) * lane_bytes + 64 * 6;
    if (bytes > static_cast<size_t>(std::numeric_limits<int>::max())) {
      width = 0;  // the buffers do not fit this geometry: the next call prepares again
      return Status::Error("a " + std::to_string(w) + " pixel wide image at " + std::to_string(drange) +
                           " disparities needs " + std::to_string(bytes >> 20) +
                           " MiB of column sums per stripe, more than one buffer holds: fewer "
                           "disparities or a narrower image");
    }
    stripe_memory.resize(nstripes);
    buffers.resize(nstripes);
    for (int s = 0; s < nstripes; ++s) {
      stripe_memory[s].create(1, static_cast<int>(bytes), CV_8UC1);
      uint8_t* p = stripe_memory[s].data;
      auto take = [&p](size_t n) {
        uint8_t* q = p;
        p += (n + 63) / 64 * 64;
        return static_cast<void*>(q);
      };
      simd::StripeBuffers& b = buffers[s];
      b.column_sums = take(static_cast<size_t>(w + 1) * padded_range * lane_bytes);
      b.window_sums = take(static_cast<size_t>(padded_range) * lane_bytes);
      b.right_cost = take(static_cast<size_t>(right_length) * lane_bytes);
      b.right_index = take(static_cast<size_t>(right_length) * lane_bytes);
      b.small_column_sums = take(static_cast<size_t>(w + 1) * padded_range * lane_bytes);
      b.small_window_sums = take(static_cast<size_t>(padded_range) * lane_bytes);
      b.right_length = right_length;
    }
    return Status::Ok();
  }
};

SadMatcher::SadMatcher() : workspace_(new Workspace) {}
SadMatcher::~SadMatcher() = default;

const char* SadMatcher::simdName() { return selectKernels().name; }

// Every kernel this CPU can run, baseline first.
std::vector<const simd::KernelSet*> usableKernels() {
  std::vector<const simd::KernelSet*> sets{&simd::baselineKernels()};
#ifdef EMBEDDED_STEREO_HAVE_AVX2_KERNEL
  if (cpuHasAvx2()) sets.push_back(&simd::avx2Kernels());
#endif
  return sets;
}

std::vector<std::string> SadMatcher::availableSimd() {
  std::vector<std::string> names;
  for (const simd::KernelSet* k : usableKernels()) names.push_back(k->name);
  return names;
}

Status SadMatcher::forceSimd(const std::string& name) {
  if (name.empty()) {
    g_forced_kernels = nullptr;
    return Status::Ok();
  }
  for (const simd::KernelSet* k : usableKernels()) {
    if (name == k->name) {
      g_forced_kernels = k;
      return Status::Ok();
    }
  }
  return Status::Error("SIMD kernel '" + name + "' is not available on this CPU");
}

Status SadMatcher::setOptions(const MatcherOptions& options) {
  Status s = validate(options);
  if (!s.ok()) return s;
  options_ = options;
  return Status::Ok();
}

Status checkMatchingInput(const cv::Mat& left, const cv::Mat& right, int window_size) {
  if (left.empty() || right.empty()) return Status::Error("left or right image is empty");
  if (left.size() != right.size()) {
    return Status::Error("left image is " + std::to_string(left.cols) + "x" +
                         std::to_string(left.rows) + " but right image is " +
                         std::to_string(right.cols) + "x" + std::to_string(right.rows));
  }
  if (left.type() != right.type()) return Status::Error("left and right images differ in type");
  if (left.type() != CV_8UC1 && left.type() != CV_16UC1) {
    return Status::Error("matching needs 8- or 16-bit single-channel grey images");
  }
  if (left.cols < window_size || left.rows < window_size) {
    return Status::Error("image " + std::to_string(left.cols) + "x" + std::to_string(left.rows) +
                         " is smaller than the " + std::to_string(window_size) + "x" +
                         std::to_string(window_size) + " window");
  }
  return Status::Ok();
}

// The matching pass over prepared images into `out` (with the small window if asked).
static Status runPass(SadMatcher::Workspace* ws, const cv::Mat& left, const cv::Mat& right,
                      const MatcherOptions& o, bool small_window, MatchingEvidence* out);

Status SadMatcher::compute(const cv::Mat& left, const cv::Mat& right, MatchingEvidence* evidence) {
  Status s = checkMatchingInput(left, right, options_.window_size);
  if (!s.ok()) return s;
  if (request_.small_window && options_.window_size < 5) {
    return Status::Error("the small-window plane needs window_size >= 5");
  }
  evidence->create(left.rows, left.cols);
  evidence->setProducer(options_, "cpu");
  if (request_.small_window) {
    evidence->small_window_disparity.create(left.rows, left.cols, CV_16SC1);
  } else {
    evidence->small_window_disparity.release();
  }
  s = runPass(workspace_.get(), left, right, options_, request_.small_window, evidence);
  if (!s.ok()) return s;
  if (request_.texture) {
    computeWindowVariance(left, options_.window_size, &evidence->texture);
  } else {
    evidence->texture.release();
  }
  return Status::Ok();
}

static Status runPass(SadMatcher::Workspace* ws, const cv::Mat& left, const cv::Mat& right,
                      const MatcherOptions& o, bool small_window, MatchingEvidence* out) {
  const int window = o.window_size;
  const int r = window / 2;
  const int rows = left.rows - 2 * r;  // centre rows r .. H-1-r
  int threads = o.threads > 0 ? o.threads : std::max(1, cv::getNumThreads());
  const int stripes = std::max(1, std::min(threads, rows / std::max(1, 2 * window)));
  const Status s = ws->prepare(left.cols, left.rows, left.type(), window, o.min_disparity,
                               o.disparity_range, stripes);
  if (!s.ok()) return s;
  const cv::Mat* l = &left;
  const cv::Mat* rt = &right;
  if (ws->wide && left.type() == CV_8UC1) {
    left.convertTo(ws->left16, CV_16U);
    right.convertTo(ws->right16, CV_16U);
    l = &ws->left16;
    rt = &ws->right16;
  }
  rt->copyTo(ws->right_padded(cv::Rect(ws->right_pad, 0, left.cols, left.rows)));

  simd::KernelArgs base;
  base.left = l;
  base.right_padded = &ws->right_padded;
  base.right_pad = ws->right_pad;
  base.width = left.cols;
  base.height = left.rows;
  base.radius = r;
  base.min_disparity = o.min_disparity;
  base.range = o.disparity_range;
  base.padded_range = ws->padded_range;
  base.right_offset = ws->right_offset;
  base.subpixel = o.subpixel;
  base.small_window = small_window;
  base.out = out;
  const simd::StripeKernel kernel = ws->wide ? ws->kernels->match16 : ws->kernels->match8;

  out->invalidateRows(0, r);
  out->invalidateRows(left.rows - r, left.rows);
  auto body = [&](const cv::Range& range) {
    for (int s = range.start; s < range.end; ++s) {
      simd::KernelArgs args = base;
      args.y_begin = r + static_cast<int>(static_cast<int64_t>(rows) * s / stripes);
      args.y_end = r + static_cast<int>(static_cast<int64_t>(rows) * (s + 1) / stripes);
      if (args.y_end > args.y_begin) kernel(args, ws->buffers[s]);
    }
  };
  if (stripes == 1) {
    body(cv::Range(0, 1));
  } else {
    cv::parallel_for_(cv::Range(0, stripes), body, stripes);
  }
  return Status::Ok();
}

}  // namespace embedded_stereo
