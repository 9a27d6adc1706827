#include "embedded_stereo/core/cost_volume_matcher.h"

#include <algorithm>
#include <cstring>
#include <limits>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "embedded_stereo/core/prefilter.h"
#include "embedded_stereo/core/sad_matcher.h"
#include "../simd/cost_volume_kernel.h"

namespace embedded_stereo {
namespace {

// The cost-volume kernels of the instruction set SadMatcher runs (forceSimd() included).
const simd::CostVolumeKernels& activeKernels() {
#ifdef EMBEDDED_STEREO_HAVE_AVX2_KERNEL
  if (std::strcmp(SadMatcher::simdName(), "avx2") == 0) return simd::avx2CostVolumeKernels();
#endif
  return simd::baselineCostVolumeKernels();
}

int roundUp(int v, int m) { return (v + m - 1) / m * m; }

bool usesCensus(const MatcherOptions& o) { return o.cost != MatchingCost::kSad; }
bool usesSad(const MatcherOptions& o) { return o.cost != MatchingCost::kCensus; }

// 8-bit form of a grey or prefiltered image: itself, or 16-bit values shifted right by 8.
const cv::Mat& toEightBit(const cv::Mat& image, cv::Mat* buffer) {
  if (image.type() == CV_8UC1) return image;
  buffer->create(image.size(), CV_8UC1);
  for (int y = 0; y < image.rows; ++y) {
    const uint16_t* in = image.ptr<uint16_t>(y);
    uint8_t* out = buffer->ptr<uint8_t>(y);
    for (int x = 0; x < image.cols; ++x) out[x] = static_cast<uint8_t>(in[x] >> 8);
  }
  return *buffer;
}

}  // namespace

int costVolumeMarginX(const MatcherOptions& o) {
  return o.window_size / 2 + (usesCensus(o) ? o.census_width / 2 : 0);
}
int costVolumeMarginY(const MatcherOptions& o) {
  return o.window_size / 2 + (usesCensus(o) ? o.census_height / 2 : 0);
}

// Scratch of one pass (or stripe): the kernel's buffers in one allocation.
struct PassMemory {
  cv::Mat memory;
  simd::CostVolumeBuffers buffers;

  // Lanes of a column's path costs: the padded range and guard lanes each side.
  static int pathStride(int padded_range, int lanes) { return padded_range + 2 * lanes; }
  // Lanes of uint16 of each buffer, in the order prepare() takes them.
  static std::vector<size_t> bufferLanes(int width, int padded_range, int window, int lanes, bool paths,
                                         int right_length) {
    const size_t row = static_cast<size_t>(width) * padded_range;
    const int stride = pathStride(padded_range, lanes);
    const size_t path_row = static_cast<size_t>(width + 2) * stride;
    std::vector<size_t> sizes{window * row, row, row, row};
    if (paths) {
      for (int i = 0; i < 6; ++i) sizes.push_back(path_row);
      for (int i = 0; i < 6; ++i) sizes.push_back(static_cast<size_t>(width + 2));
      sizes.push_back(stride);
      sizes.push_back(stride);
    }
    sizes.push_back(right_length);
    sizes.push_back(right_length);
    return sizes;
  }
  static size_t bytes(const std::vector<size_t>& sizes) {
    size_t total = 0;
    for (size_t s : sizes) total += (s * 2 + 63) / 64 * 64;
    return total;
  }

  // One block of the buffers of `sizes` (bufferLanes(); compute() has checked that the block
  // is at most INT_MAX bytes).
  void prepare(const std::vector<size_t>& sizes, int padded_range, int lanes, bool paths, int right_length) {
    memory.create(1, static_cast<int>(bytes(sizes)), CV_8UC1);
    uint8_t* p = memory.data;
    size_t next = 0;
    auto take = [&]() {
      uint16_t* q = reinterpret_cast<uint16_t*>(p);
      p += (sizes[next++] * 2 + 63) / 64 * 64;
      return q;
    };
    simd::CostVolumeBuffers& b = buffers;
    b = simd::CostVolumeBuffers();
    b.pixel_rows = take();
    b.column_sums = take();
    b.cost_row = take();
    b.sum_row = take();
    if (paths) {
      for (int parity = 0; parity < 2; ++parity) {
        for (int k = 0; k < 3; ++k) b.path_rows[parity][k] = take();
      }
      for (int parity = 0; parity < 2; ++parity) {
        for (int k = 0; k < 3; ++k) b.path_mins[parity][k] = take();
      }
      b.along_row[0] = take();
      b.along_row[1] = take();
    }
    b.path_stride = pathStride(padded_range, lanes);
    b.path_offset = lanes;
    b.right_cost = take();
    b.right_index = take();
    b.right_length = right_length;
  }
};

struct CostVolumeMatcher::Workspace {
  // Geometry the buffers were made for (and the options that shape them).
  int width = 0, height = 0, type = -1, passes = 0, stripes = 0;
  MatcherOptions options;
  const simd::CostVolumeKernels* kernels = nullptr;
  int padded_range = 0, right_pad = 0, padded_cols = 0, right_offset = 0, right_length = 0;
  cv::Mat left_filtered, right_filtered, left8_buffer, right8_buffer, grey8_buffer;
  cv::Mat left8, grey8;  // headers of the 8-bit images the kernels read (inputs or buffers)
  cv::Mat right_padded;
  cv::Mat census_codes;
  std::vector<cv::Mat> left_census, right_census;
  std::vector<PassMemory> memory;  // one per pass or stripe
  cv::Mat volumes[2];              // rows of stored pass sums: height x (width * padded_range)

  bool matches(int w, int h, int t, const MatcherOptions& o, int np, int ns) const {
    return w == width && h == height && t == type && np == passes && ns == stripes &&
           kernels == &activeKernels() && o.window_size == options.window_size &&
           o.min_disparity == options.min_disparity && o.disparity_range == options.disparity_range &&
           o.cost == options.cost && o.census_width == options.census_width &&
           o.census_height == options.census_height && o.aggregation == options.aggregation;
  }
};

CostVolumeMatcher::CostVolumeMatcher() : workspace_(new Workspace) {}
CostVolumeMatcher::~CostVolumeMatcher() = default;

Status CostVolumeMatcher::setOptions(const MatcherOptions& options) {
  Status s = validate(options);
  if (!s.ok()) return s;
  options_ = options;
  for (int g = 0; g < 256; ++g) {
    const int p2 = options.sgm_p2_gradient == 0
                       ? options.sgm_p2
                       : options.sgm_p2 * options.sgm_p2_gradient / (options.sgm_p2_gradient + g);
    p2_of_gradient_[g] = static_cast<uint16_t>(std::max(options.sgm_p1, p2));
  }
  return Status::Ok();
}

namespace {

// Census byte planes of an image (any depth) through the uint64 codes, for CV_16UC1 input.
void censusPlanesFromCodes(const cv::Mat& codes, int bits, int pad, int cols, std::vector<cv::Mat>* planes) {
  const int bytes = (bits + 7) / 8;
  planes->resize(bytes);
  for (int b = 0; b < bytes; ++b) {
    cv::Mat& p = (*planes)[b];
    if (p.rows != codes.rows || p.cols != cols || p.type() != CV_8UC1) {
      p.create(codes.rows, cols, CV_8UC1);
      p.setTo(0);  // the padding; every code column is written below
    }
    for (int y = 0; y < codes.rows; ++y) {
      const uint64_t* c = codes.ptr<uint64_t>(y);
      uint8_t* out = p.ptr<uint8_t>(y) + pad;
      for (int x = 0; x < codes.cols; ++x) out[x] = static_cast<uint8_t>(c[x] >> (8 * b));
    }
  }
}

}  // namespace

Status CostVolumeMatcher::compute(const cv::Mat& left_grey, const cv::Mat& right_grey,
                                  MatchingEvidence* evidence) {
  const MatcherOptions& o = options_;
  Status s = checkMatchingInput(left_grey, right_grey, o.window_size);
  if (!s.ok()) return s;
  const int mx = costVolumeMarginX(o), my = costVolumeMarginY(o);
  const int W = left_grey.cols, H = left_grey.rows;
  if (W < 2 * mx + 1 || H < 2 * my + 1) {
    return Status::Error("image " + std::to_string(W) + "x" + std::to_string(H) +
                         " is smaller than the window and census window (" +
                         std::to_string(2 * mx + 1) + "x" + std::to_string(2 * my + 1) + ")");
  }
  evidence->create(H, W);
  evidence->setProducer(o, "cpu");
  evidence->small_window_disparity.release();
  evidence->texture.release();

  const int threads = o.threads > 0 ? o.threads : std::max(1, cv::getNumThreads());
  const int rows = H - 2 * my;
  // Window aggregation: row stripes; semi-global: one pass, or path groups on two threads.
  const int paths = sgmPaths(o);
  int passes = 1, stripes = 1;
  if (paths == 0) {
    stripes = std::max(1, std::min(threads, rows / std::max(1, 2 * o.window_size + 2 * my)));
  } else if (threads > 1) {
    passes = 2;
    stripes = threads;
  }
  Workspace& ws = *workspace_;
  const simd::CostVolumeKernels& k = activeKernels();
  if (!ws.matches(W, H, left_grey.type(), o, passes, stripes)) {
    const int padded_range = roundUp(o.disparity_range, 2 * k.lanes);
    const int dmax = maxDisparity(o);
    const int right_offset = std::max(0, dmax - mx);
    const int right_length = roundUp(W + padded_range + std::abs(dmax) + right_offset + 2 * k.lanes, k.lanes);
    const bool single_pass_wta = paths == 0 || (passes == 1 && paths == 4);
    const int memories = paths == 0 ? stripes : std::max(passes, single_pass_wta ? 1 : stripes);
    const int volumes = single_pass_wta ? 0 : passes;
    // Refused before anything is allocated: a block cv::Mat cannot index, or more memory than
    // a frame may take (a frame too large for its options is an error, not a crash).
    // (A pass block holds rows of W * padded_range lanes of 2 bytes: within INT_MAX, so are the
    // volumes' rows.)
    const std::vector<size_t> pass_sizes =
        PassMemory::bufferLanes(W, padded_range, o.window_size, k.lanes, paths > 0, right_length);
    const size_t pass_bytes = PassMemory::bytes(pass_sizes);
    const size_t volume_bytes = static_cast<size_t>(W) * padded_range * H * 2;
    const size_t total = memories * pass_bytes + volumes * volume_bytes;
    if (pass_bytes > static_cast<size_t>(std::numeric_limits<int>::max()) || total > kMaxCostVolumeMemory) {
      return Status::Error(
          "a " + std::to_string(W) + "x" + std::to_string(H) + " image at " +
          std::to_string(o.disparity_range) + " disparities needs " + std::to_string(total >> 20) +
          " MiB of cost-volume memory (" + std::to_string(memories) + " row buffer(s) of " +
          std::to_string(pass_bytes >> 20) + " MiB, " + std::to_string(volumes) + " stored volume(s) of " +
          std::to_string(volume_bytes >> 20) + " MiB), more than the " +
          std::to_string(kMaxCostVolumeMemory >> 20) + " MiB the matcher takes: fewer disparities, a "
          "smaller image, or sgm4 on one thread (no stored volume)");
    }
    ws.width = W, ws.height = H, ws.type = left_grey.type(), ws.passes = passes, ws.stripes = stripes;
    ws.options = o;
    ws.kernels = &k;
    ws.padded_range = padded_range;
    ws.right_pad = std::max(0, dmax);
    ws.padded_cols = W + ws.right_pad + std::max(0, -dmax) + ws.padded_range + 4 * k.lanes;
    ws.right_padded.create(H, ws.padded_cols, CV_8UC1);
    ws.right_padded.setTo(0);
    ws.right_offset = right_offset;
    ws.right_length = right_length;
    ws.memory.resize(memories);
    for (PassMemory& m : ws.memory) {
      m.prepare(pass_sizes, ws.padded_range, k.lanes, paths > 0, ws.right_length);
    }
    for (int v = 0; v < 2; ++v) {
      if (v < volumes) {
        ws.volumes[v].create(H, W * ws.padded_range, CV_16UC1);
        ws.volumes[v].setTo(0);
      } else {
        ws.volumes[v].release();
      }
    }
  }

  // Inputs of the kernels, all 8-bit: prefiltered images (SAD), census planes, grey (P2).
  simd::CostVolumeFrame f;
  f.width = W, f.height = H, f.radius = o.window_size / 2, f.margin_x = mx, f.margin_y = my;
  f.right_pad = ws.right_pad;
  f.min_disparity = o.min_disparity, f.range = o.disparity_range, f.padded_range = ws.padded_range;
  f.invalid_cost = maxWindowCost(o);
  f.p1 = o.sgm_p1;
  f.subpixel = o.subpixel;
  f.out = evidence;
  f.right_offset = ws.right_offset;
  if (usesSad(o)) {
    const cv::Mat left_f = applyPrefilter(left_grey, o.prefilter, o.prefilter_cap, &ws.left_filtered);
    const cv::Mat right_f = applyPrefilter(right_grey, o.prefilter, o.prefilter_cap, &ws.right_filtered);
    ws.left8 = toEightBit(left_f, &ws.left8_buffer);
    toEightBit(right_f, &ws.right8_buffer).copyTo(ws.right_padded(cv::Rect(ws.right_pad, 0, W, H)));
    f.left_filtered = &ws.left8;
    f.right_padded = &ws.right_padded;
  }
  if (usesCensus(o)) {
    const int bits = o.census_width * o.census_height - 1;
    if (left_grey.type() == CV_8UC1) {
      k.census(left_grey, o.census_width, o.census_height, 0, W + 4 * k.lanes, &ws.left_census);
      k.census(right_grey, o.census_width, o.census_height, ws.right_pad, ws.padded_cols, &ws.right_census);
    } else {
      computeCensusCodes(left_grey, o.census_width, o.census_height, &ws.census_codes);
      censusPlanesFromCodes(ws.census_codes, bits, 0, W + 4 * k.lanes, &ws.left_census);
      computeCensusCodes(right_grey, o.census_width, o.census_height, &ws.census_codes);
      censusPlanesFromCodes(ws.census_codes, bits, ws.right_pad, ws.padded_cols, &ws.right_census);
    }
    f.left_census = &ws.left_census;
    f.right_census = &ws.right_census;
  }
  ws.grey8 = toEightBit(left_grey, &ws.grey8_buffer);
  f.grey = &ws.grey8;
  f.p2_of_gradient = p2_of_gradient_.data();

  evidence->invalidateRows(0, my);
  evidence->invalidateRows(H - my, H);
  const int y0 = my, y1 = H - 1 - my;
  using simd::PassOutput;
  const unsigned all = simd::kPathAlongRow | simd::kPathAcrossRows | simd::kPathDiagonalA | simd::kPathDiagonalB;
  // First centre row of stripe i (of `stripes`); stripe i ends where i + 1 begins.
  auto stripeBegin = [&](int i) { return y0 + static_cast<int>(static_cast<int64_t>(rows) * i / stripes); };
  if (paths == 0) {
    auto body = [&](const cv::Range& range) {
      for (int i = range.start; i < range.end; ++i) {
        simd::CostVolumePass p;
        p.y_first = stripeBegin(i);
        p.y_last = stripeBegin(i + 1) - 1;
        if (p.y_last >= p.y_first) k.run_pass(f, p, ws.memory[i].buffers);
      }
    };
    if (stripes == 1) {
      body(cv::Range(0, 1));
    } else {
      cv::parallel_for_(cv::Range(0, stripes), body, stripes);
    }
    return Status::Ok();
  }
  // Semi-global passes.
  simd::CostVolumePass first, second;
  first.y_first = second.y_first = y0;
  first.y_last = second.y_last = y1;
  if (paths == 4) {
    first.paths = all;
    if (passes == 2) {
      first.paths = simd::kPathAlongRow | simd::kPathAcrossRows;
      second.paths = simd::kPathDiagonalA | simd::kPathDiagonalB;
    }
  } else {
    first.paths = second.paths = all;
    second.sx = second.sy = -1;
    second.y_first = y1;
    second.y_last = y0;
  }
  if (passes == 1) {
    if (paths == 4) {
      k.run_pass(f, first, ws.memory[0].buffers);
    } else {
      first.output = PassOutput::kStore;
      first.volume = ws.volumes[0].ptr<uint16_t>();
      k.run_pass(f, first, ws.memory[0].buffers);
      second.output = PassOutput::kAddWta;
      second.add_volume = ws.volumes[0].ptr<uint16_t>();
      k.run_pass(f, second, ws.memory[0].buffers);
    }
    return Status::Ok();
  }
  // Path parallelism: the two passes at once into their own volumes, then winner-take-all of
  // their sums in row stripes. Sums are associative (no searched sum saturates), so the result
  // is the single-threaded one bit for bit.
  first.output = second.output = PassOutput::kStore;
  first.volume = ws.volumes[0].ptr<uint16_t>();
  second.volume = ws.volumes[1].ptr<uint16_t>();
  cv::parallel_for_(cv::Range(0, 2), [&](const cv::Range& range) {
    for (int i = range.start; i < range.end; ++i) k.run_pass(f, i == 0 ? first : second, ws.memory[i].buffers);
  }, 2);
  cv::parallel_for_(cv::Range(0, stripes), [&](const cv::Range& range) {
    for (int i = range.start; i < range.end; ++i) {
      k.combine_wta(f, ws.volumes[0].ptr<uint16_t>(), ws.volumes[1].ptr<uint16_t>(), stripeBegin(i),
                    stripeBegin(i + 1), ws.memory[i].buffers);
    }
  }, stripes);
  return Status::Ok();
}

}  // namespace embedded_stereo
