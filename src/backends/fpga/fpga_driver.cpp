#include "fpga_driver.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <ctime>
#include <thread>

#include "embedded_stereo/core/confidence/confidence_checks.h"
#include "embedded_stereo/core/disparity.h"
#include "embedded_stereo/core/row_dispatch.h"
#include "embedded_stereo/core/subpixel.h"
#include "pixel_words.h"
#include "timing_model.h"

namespace embedded_stereo {
namespace fpga {
namespace {

// Waits until `done()` holds, polling every 0.2 ms (for probes and resets, not per frame).
template <typename Predicate>
bool waitFor(Predicate done, double timeout_s) {
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  while (!done()) {
    if (std::chrono::steady_clock::now() > deadline) return false;
    std::this_thread::sleep_for(std::chrono::microseconds(200));
  }
  return true;
}

// A disparity index field (1 + index, 0 none) -> disparity * scale, or invalid.
inline int16_t disparityOf(int index, int dmin, int scale) {
  return index ? static_cast<int16_t>((dmin + index - 1) * scale) : kInvalidDisparity16;
}

// A cost word -> cost (kNoCost -> kMaxCost).
inline Cost costOf(uint16_t word) { return word == result::kNoCost ? kMaxCost : static_cast<Cost>(word); }

// A result row's planes -> the evidence rows, in one loop that vectorises (selects, no
// branches); `disparity_out` gets the best disparity in fixed point.
EMBEDDED_STEREO_ROW_CLONES
void wordsRow(const uint16_t* __restrict indices, const uint16_t* __restrict right,
              const uint16_t* __restrict best_cost, const uint16_t* __restrict second_cost, int dmin, int n,
              int16_t* __restrict best_out, int16_t* __restrict second_out, int16_t* __restrict right_out,
              int16_t* __restrict disparity_out, Cost* __restrict best_cost_out,
              Cost* __restrict second_cost_out) {
  using namespace result;
  for (int x = 0; x < n; ++x) {
    const int best = (indices[x] & INDICES_BEST_INDEX) >> INDICES_BEST_INDEX_SHIFT;
    best_out[x] = disparityOf(best, dmin, 1);
    disparity_out[x] = disparityOf(best, dmin, kSubpixelScale);
    second_out[x] = disparityOf((indices[x] & INDICES_SECOND_INDEX) >> INDICES_SECOND_INDEX_SHIFT, dmin, 1);
    right_out[x] = disparityOf((right[x] & RIGHT_RIGHT_INDEX) >> RIGHT_RIGHT_INDEX_SHIFT, dmin, 1);
    best_cost_out[x] = costOf(best_cost[x]);
    second_cost_out[x] = costOf(second_cost[x]);
  }
}

// refineSubpixelRow() for one method, in a loop that vectorises (selects, no branches).
// Device costs are below 2^16, so the arithmetic fits 32 bits. The same quotient in double;
// refineSubpixel()'s clamp of q to +-kSubpixelScale and rounding half away from zero
// (q + copysign(0.5, q), truncated; q < 0 exactly when num < 0) become the rounded magnitude,
// clamped, with num's sign: the same offsets, without the floating-point comparisons that keep
// GCC from vectorising.
template <Subpixel kMethod>
EMBEDDED_STEREO_ROW_CLONES void refineRow(const int16_t* __restrict best, const Cost* __restrict best_cost,
                                          const uint16_t* __restrict minus, const uint16_t* __restrict plus,
                                          int16_t* __restrict out, int n) {
  for (int x = 0; x < n; ++x) {
    const int d = best[x], base = d * kSubpixelScale;
    const bool known = (minus[x] != result::kNoCost) & (plus[x] != result::kNoCost) & (d != kInvalidDisparity16);
    const int cm = minus[x], cp = plus[x], c = std::min(best_cost[x], 0xFFFF);  // kMaxCost: not known
    const int den = kMethod == Subpixel::kEquiangular ? 2 * std::max(cm - c, cp - c) : 2 * (cm - 2 * c + cp);
    const int num = (cm - cp) * kSubpixelScale;
    const double q = static_cast<double>(num) / static_cast<double>(den > 0 ? den : 1);
    const int magnitude = std::min(static_cast<int>(std::fabs(q) + 0.5), kSubpixelScale / 2);
    const int offset = num < 0 ? -magnitude : magnitude;
    const int refined = known && den > 0 ? base + offset : base;  // den <= 0: flat, no information
    out[x] = d == kInvalidDisparity16 ? kInvalidDisparity16 : static_cast<int16_t>(refined);
  }
}

// One result row (its planes, read back) -> the evidence row y.
void convertRow(const uint16_t* words, int y, int W, const MatcherOptions& o, MatchingEvidence* e) {
  auto plane = [&](int word) { return words + static_cast<size_t>(word) * W; };  // the row's planes
  int16_t* best = e->best_disparity.ptr<int16_t>(y);
  int16_t* disparity = e->disparity.ptr<int16_t>(y);
  Cost* best_cost = e->best_cost.ptr<Cost>(y);
  wordsRow(plane(result::INDICES), plane(result::RIGHT), plane(result::BEST_COST), plane(result::SECOND_COST),
           o.min_disparity, W, best, e->second_disparity.ptr<int16_t>(y), e->right_disparity.ptr<int16_t>(y),
           disparity, best_cost, e->second_cost.ptr<Cost>(y));
  switch (o.subpixel) {
    case Subpixel::kOff: break;
    case Subpixel::kEquiangular:
    case Subpixel::kParabola:
      refineSubpixelRow(best, best_cost, plane(result::COST_MINUS), plane(result::COST_PLUS), o.subpixel,
                        disparity, W);
      break;
  }
}

// The planes of a result row, for the checks of checkResultRow() (one loop without branches:
// the flags of every pixel or-ed together).
EMBEDDED_STEREO_ROW_CLONES
bool resultRowPlausible(const uint16_t* __restrict indices, const uint16_t* __restrict right,
                        const uint16_t* __restrict best_cost, const uint16_t* __restrict second_cost,
                        const uint16_t* __restrict minus, const uint16_t* __restrict plus, int W, int r, int dmin,
                        int range, int max_cost) {
  using namespace result;
  int bad = 0;
  for (int x = 0; x < W; ++x) {
    const int best = (indices[x] & INDICES_BEST_INDEX) >> INDICES_BEST_INDEX_SHIFT;
    const int second = (indices[x] & INDICES_SECOND_INDEX) >> INDICES_SECOND_INDEX_SHIFT;
    const int view = (right[x] & RIGHT_RIGHT_INDEX) >> RIGHT_RIGHT_INDEX_SHIFT;
    const int pixel = (x >= r) & (x <= W - 1 - r);
    const int xb = x - (dmin + best - 1), xs = x - (dmin + second - 1), xl = x + dmin + view - 1;
    const int bc = best_cost[x], sc = second_cost[x], cm = minus[x], cp = plus[x];
    const int spread = second - best;
    bad |= (best > range) | (second > range) | (view > range);
    bad |= (right[x] & ~(RIGHT_RIGHT_INDEX | RIGHT_BELOW_LOW | RIGHT_ABOVE_HIGH)) != 0;
    bad |= (best == 0) & ((second != 0) | (bc != kNoCost) | (cm != kNoCost) | (cp != kNoCost));
    bad |= (best != 0) & ((pixel == 0) | (xb < r) | (xb > W - 1 - r) | (bc > max_cost));
    bad |= (second != 0) & ((xs < r) | (xs > W - 1 - r) | (sc > max_cost) | (sc < bc) | (spread < 2 && spread > -2));
    bad |= (view != 0) & ((pixel == 0) | (xl < r) | (xl > W - 1 - r));
    bad |= (cm != kNoCost) & ((cm < bc) | (cm > max_cost));
    bad |= (cp != kNoCost) & ((cp < bc) | (cp > max_cost));
  }
  return bad == 0;
}

}  // namespace

double threadCpuMs() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return t.tv_sec * 1e3 + t.tv_nsec * 1e-6;
}

bool checkResultRow(const uint16_t* words, int W, int window, int dmin, int range, int prefilter, int cap,
                    int result_words) {
  if (W < 1 || range < 1 || range > 255) return false;
  auto plane = [&](int word) { return words + static_cast<size_t>(word) * W; };
  // Without the neighbour-cost planes the best cost's plane stands in for them (always plausible).
  const bool neighbours = result_words == result::kWordsPerPixel;
  const int max_cost = window * window * (prefilter ? 2 * cap : 255);
  return resultRowPlausible(plane(result::INDICES), plane(result::RIGHT), plane(result::BEST_COST),
                            plane(result::SECOND_COST), plane(neighbours ? result::COST_MINUS : result::BEST_COST),
                            plane(neighbours ? result::COST_PLUS : result::BEST_COST), W, window / 2, dmin, range,
                            max_cost);
}

void refineSubpixelRow(const int16_t* best, const Cost* best_cost, const uint16_t* minus, const uint16_t* plus,
                       Subpixel method, int16_t* disparity, int n) {
  if (method == Subpixel::kEquiangular) refineRow<Subpixel::kEquiangular>(best, best_cost, minus, plus, disparity, n);
  if (method == Subpixel::kParabola) refineRow<Subpixel::kParabola>(best, best_cost, minus, plus, disparity, n);
}

const char* toString(DeviceFault fault) {
  switch (fault) {
    case DeviceFault::kNone: return "none";
    case DeviceFault::kTimeout: return "timeout";
    case DeviceFault::kDeviceError: return "device error";
    case DeviceFault::kFrameId: return "frame id mismatch";
    case DeviceFault::kChecksum: return "checksum mismatch";
    case DeviceFault::kGone: return "device gone";
    case DeviceFault::kInputChecksum: return "input checksum mismatch";
    case DeviceFault::kImplausible: return "implausible results";
    case DeviceFault::kVerification: return "verification mismatch";
  }
  return "?";
}

double FrameReport::modelledSeconds() const {
  return cycles / timing::kLogicClockHz + (bus_words - hidden_bus_words) * timing::kCpuBusWordSeconds;
}

CompactChecks compactChecksOf(const ConfidenceOptions& o) {
  CompactChecks c;
  c.left_right = o.left_right_check;
  c.left_right_max_diff = o.left_right_max_diff;
  c.uniqueness = o.uniqueness_check;
  c.uniqueness_ratio = o.uniqueness_ratio;
  c.cost_thresholds = o.cost_threshold_check;
  c.cost_low = o.cost_low;
  c.cost_high = o.cost_high;
  return c;
}

bool compactChecksFit(const CompactChecks& c) {
  return c.left_right_max_diff >= 0 && c.left_right_max_diff <= 255 && c.uniqueness_ratio >= 0 &&
         uniquenessRatioSteps(c.uniqueness_ratio) <= 10 * result::kUniquenessOne;
}

void setCompactRegisters(const CompactChecks& c, Subpixel subpixel, int window_size, BandRegisters* b) {
  b->checks = (c.left_right ? bits::CHECKS_LEFT_RIGHT : 0) | (c.uniqueness ? bits::CHECKS_UNIQUENESS : 0) |
              (c.cost_thresholds ? bits::CHECKS_COST_THRESHOLDS : 0) |
              ((subpixel == Subpixel::kEquiangular ? 1 : subpixel == Subpixel::kParabola ? 2 : 0)
               << bits::CHECKS_SUBPIXEL_SHIFT);
  b->lr_max_diff = c.left_right_max_diff;
  b->uniqueness_ratio = uniquenessRatioSteps(c.uniqueness_ratio);
  if (c.cost_thresholds) {
    // CostThresholdCheck's window costs, within what a 16-bit register compares: device costs
    // are below 2^15, so a threshold beyond either end acts as the end.
    const CostThresholds t = costThresholds(c.cost_low, c.cost_high, window_size);
    b->cost_low = static_cast<int>(std::min<Cost>(std::max<Cost>(t.low, 0), 0xFFFF));
    b->cost_high = static_cast<int>(std::min<Cost>(t.high, 0xFFFF));
    if (t.high < 0) b->cost_low = 1, b->cost_high = 0;  // no cost passes
  }
}

BandRegisters bandRegisters(const Band& band, int width, const MatcherOptions& o, const CompactChecks* compact,
                            const FramePair* frames) {
  BandRegisters b;
  b.width = width;
  b.height = band.input_rows;
  b.stride = rowWords(width);
  b.window = o.window_size;
  b.min_disparity = o.min_disparity;
  b.range = o.disparity_range;
  b.prefilter = o.prefilter == Prefilter::kSobelX ? 1 : 0;
  b.prefilter_cap = o.prefilter_cap;
  b.output_first_row = band.output_first - band.input_first;
  b.output_rows = band.output_rows;
  b.result_words = compact ? result::kCompactWords : resultWordsFor(o);
  if (compact) setCompactRegisters(*compact, o.subpixel, o.window_size, &b);
  if (frames) {
    b.left_base = frames->base[0] + static_cast<uint32_t>(band.input_first) * b.stride;
    b.right_base = frames->base[1] + static_cast<uint32_t>(band.input_first) * b.stride;
    b.result_base = 0;
    return b;
  }
  b.left_base = 0;
  b.right_base = b.inputWords();
  b.result_base = 2 * b.inputWords();
  return b;
}

bool checkCompactRow(const uint16_t* words, int W, int window, int dmin, int range) {
  const int r = window / 2, lowest = dmin * kSubpixelScale - kSubpixelScale / 2,
            highest = (dmin + range - 1) * kSubpixelScale + kSubpixelScale / 2;
  int bad = 0;
  for (int x = 0; x < W; ++x) {
    const int v = static_cast<int16_t>(words[x]);
    const int valid = v != kInvalidDisparity16;
    const int pixel = (x >= r) & (x <= W - 1 - r);
    bad |= valid & ((pixel == 0) | (v < lowest) | (v > highest));
  }
  return bad == 0;
}

int resultWordsFor(const MatcherOptions& options) {
  return options.subpixel == Subpixel::kOff ? result::kWordsWithoutNeighbourCosts : result::kWordsPerPixel;
}

std::vector<Band> planBands(int width, int height, const MatcherOptions& o, uint32_t sram_words) {
  return planBands(width, height, o.window_size, o.prefilter == Prefilter::kSobelX, resultWordsFor(o), sram_words);
}

uint32_t coreSramWords(const DeviceMemory& m) {
  if (m.read(reg::CAMERA_BUFFERS) == 0) return kSramWords;
  return std::min(kSramWords, m.read32(reg::CAMERA_BASE_LO));
}

namespace {

// Bands of at most as many output rows as fit `sram_words`, given the words an output row and
// a band beside them take.
std::vector<Band> planRows(int width, int height, int window, bool prefilter, int64_t per_output_row,
                           int64_t per_band, uint32_t sram_words, int max_rows = INT32_MAX) {
  const int r = window / 2, context = r + (prefilter ? 1 : 0);
  const int first = r, rows = height - 2 * r;  // output rows r .. height-1-r
  if (rows < 1 || width < 1) return {};
  const int64_t most = std::min<int64_t>((static_cast<int64_t>(sram_words) - per_band) / per_output_row, max_rows);
  if (most < 1) return {};
  const int count = static_cast<int>((rows + most - 1) / most);
  const int size = (rows + count - 1) / count;
  std::vector<Band> bands;
  for (int o = first; o < first + rows; o += size) {
    Band b;
    b.output_first = o;
    b.output_rows = std::min(size, first + rows - o);
    b.input_first = std::max(o - context, 0);
    b.input_rows = std::min(o + b.output_rows + context, height) - b.input_first;
    bands.push_back(b);
  }
  return bands;
}

}  // namespace

std::vector<Band> planBands(int width, int height, int window, bool prefilter, int result_words, uint32_t sram_words) {
  // Both input bands and the results: the inputs' context rows above and below once a band.
  const int64_t stride = (width + 1) / 2, context = window / 2 + (prefilter ? 1 : 0);
  return planRows(width, height, window, prefilter, 2 * stride + static_cast<int64_t>(width) * result_words,
                  2 * stride * 2 * context, sram_words);
}

std::vector<Band> planBandsInPlace(int width, int height, int window, bool prefilter, int result_words,
                                   uint32_t sram_words, bool overlap) {
  if (!overlap) {
    return planRows(width, height, window, prefilter, static_cast<int64_t>(width) * result_words, 0, sram_words);
  }
  // Two result regions, and bands no taller than the overlap wants them.
  const int rows = height - 2 * (window / 2);
  return planRows(width, height, window, prefilter, static_cast<int64_t>(width) * result_words, 0, sram_words / 2,
                  overlapBandRows(width, rows, window));
}

Status FpgaDriver::open(const std::string& device, double timeout_s) {
  link_.reset();
  std::unique_ptr<DeviceLink> link;
  const Status s = openDeviceLink(device, &link);
  if (!s.ok()) return s;
  return open(std::shared_ptr<DeviceLink>(std::move(link)), timeout_s);
}

Status FpgaDriver::open(std::shared_ptr<DeviceLink> link, double timeout_s) {
  link_.reset();
  const std::string device = link->name();
  DeviceMemory m = link->memory();
  deviceBarrier();
  const uint16_t magic = m.read(reg::IDENTITY_MAGIC), version = m.read(reg::IDENTITY_VERSION);
  char text[160];
  if (magic != kMagic) {
    std::snprintf(text, sizeof(text), "%s is not the stereo core: IDENTITY_MAGIC 0x%04x, not 0x%04x",
                  device.c_str(), magic, kMagic);
    return Status::Error(text);
  }
  if (version != kVersion) {
    std::snprintf(text, sizeof(text), "%s has interface version %u; this driver speaks %u",
                  device.c_str(), version, kVersion);
    return Status::Error(text);
  }
  if (m.read(reg::LIMIT_MAX_WIDTH) != limits::kMaxWidth || m.read(reg::LIMIT_MAX_RANGE) != limits::kMaxRange ||
      m.read(reg::LIMIT_PARALLEL) != limits::kParallelDisparities) {
    return Status::Error(device + " reports limits other than hw/registers.yaml's");
  }
  compact_ = (m.read(reg::CAPABILITIES) & bits::CAPABILITIES_COMPACT) != 0;
  overlap_ = (m.read(reg::CAPABILITIES) & bits::CAPABILITIES_OVERLAP) != 0;
  link_ = std::move(link);
  if (!reset(timeout_s)) {
    link_.reset();
    return Status::Error(device + " does not acknowledge RESET within " + std::to_string(timeout_s) + " s");
  }
  return Status::Ok();
}

bool FpgaDriver::reset(double timeout_s) {
  if (!link_) return false;
  DeviceMemory m = link_->memory();
  const uint16_t before = m.read(reg::RESETS);
  m.write(reg::CONTROL, bits::CONTROL_RESET);
  if (!link_->notifyControlWrite()) return false;
  const bool taken = waitFor([&] {
    return m.read(reg::RESETS) != before && !(m.read(reg::CONTROL) & bits::CONTROL_RESET);
  }, timeout_s);
  link_->drainInterrupts();
  return taken;
}

DeviceFault FpgaDriver::match(const cv::Mat& left, const cv::Mat& right, const MatcherOptions& options,
                              double timeout_s, MatchingEvidence* evidence, std::string* reason,
                              FrameReport* report) {
  Input input;
  input.left = &left;
  input.right = &right;
  return runFrame(input, options, nullptr, timeout_s, evidence, nullptr, reason, report);
}

DeviceFault FpgaDriver::matchCompact(const cv::Mat& left, const cv::Mat& right, const MatcherOptions& options,
                                     const CompactChecks& checks, double timeout_s, cv::Mat* disparity,
                                     std::string* reason, FrameReport* report) {
  Input input;
  input.left = &left;
  input.right = &right;
  return runFrame(input, options, &checks, timeout_s, nullptr, disparity, reason, report);
}

DeviceFault FpgaDriver::matchCompactInPlace(const FramePair& frames, const MatcherOptions& options,
                                            const CompactChecks& checks, double timeout_s, cv::Mat* disparity,
                                            std::string* reason, FrameReport* report) {
  Input input;
  input.frames = &frames;
  return runFrame(input, options, &checks, timeout_s, nullptr, disparity, reason, report);
}

DeviceFault FpgaDriver::runFrame(const Input& input, const MatcherOptions& options, const CompactChecks* compact,
                                 double timeout_s, MatchingEvidence* evidence, cv::Mat* disparity,
                                 std::string* reason, FrameReport* report) {
  *report = FrameReport();
  if (!link_) {
    *reason = "no device open";
    return DeviceFault::kGone;
  }
  if (compact && (!compact_ || !compactChecksFit(*compact))) {
    *reason = compact_ ? "the checks do not fit the device's registers" : "the device has no compact mode";
    return DeviceFault::kDeviceError;
  }
  const uint32_t sram_words = coreSramWords(link_->memory());
  const int W = input.width(), H = input.height();
  const bool sobel = options.prefilter == Prefilter::kSobelX;
  if (input.frames && (W > limits::kMaxWidth || !compact)) {
    *reason = input.frames->width > limits::kMaxWidth ? "the camera frames are wider than the core's rows"
                                                      : "pairs in place are matched in the compact mode only";
    return DeviceFault::kDeviceError;
  }
  // The overlap for pairs matched in place (nothing to upload for the next band).
  const bool overlap = input.frames && overlap_;
  const std::vector<Band> bands =
      input.frames ? planBandsInPlace(W, H, options.window_size, sobel, result::kCompactWords, sram_words, overlap)
      : compact    ? planBands(W, H, options.window_size, sobel, result::kCompactWords, sram_words)
                   : planBands(W, H, options, sram_words);
  uint32_t region_words = 0;  // the results of a band, each of the two regions with the overlap
  for (const Band& band : bands) region_words = std::max<uint32_t>(region_words, band.output_rows * W);
  if (bands.empty() || bands.size() > static_cast<size_t>(kMaxBands)) {
    *reason = "the " + std::to_string(sram_words) + " SRAM words below the camera frame buffers hold " +
              (bands.empty() ? std::string("no band") : "more than " + std::to_string(kMaxBands) + " bands") +
              " of this frame";
    return DeviceFault::kDeviceError;
  }
  const int r = options.window_size / 2;
  // Rows no window fits: invalid, as the CPU leaves them.
  if (compact) {
    disparity->create(H, W, CV_16SC1);
    disparity->rowRange(0, r).setTo(kInvalidDisparity16);
    disparity->rowRange(H - r, H).setTo(kInvalidDisparity16);
  } else {
    evidence->create(H, W);
    evidence->invalidateRows(0, r);
    evidence->invalidateRows(H - r, H);
  }
  if (input.frames) {
    // The camera interfaces' line checksums of both frames, read once (the pixels are not).
    const double started = threadCpuMs();
    const DeviceMemory m = link_->memory();
    deviceBarrier();
    for (int v = 0; v < 2; ++v) {
      line_sums_[v].resize(H);
      for (int y = 0; y < H; ++y) line_sums_[v][y] = input.frames->lineChecksum(m, v, y);
    }
    report->bus_words += 2ull * H * camera::kLineChecksumWords;
    report->drive_cpu_ms += threadCpuMs() - started;
  }
  frame_number_ = static_cast<uint16_t>((frame_number_ + 1) & ((1 << (16 - 6)) - 1));
  // Each band: started, waited for, read back. With the overlap, band k + 1 is started (its
  // results into the other region) before band k is read back, so the read-back runs beside it.
  const size_t n = bands.size();
  RunningBand runs[2];
  auto prepare = [&](size_t k) {
    RunningBand& run = runs[k % 2];
    run = RunningBand();
    run.band = bands[k];
    run.index = static_cast<int>(k);
    run.registers = bandRegisters(bands[k], W, options, compact, input.frames);
    if (overlap) run.registers.result_base = static_cast<uint32_t>(k % 2) * region_words;
    return &run;
  };
  std::vector<uint64_t>& read_words = overlap_words_;
  std::vector<uint64_t>& cycles = overlap_cycles_;
  read_words.clear();
  cycles.clear();
  DeviceFault fault = startBand(prepare(0), input, reason, report);
  if (fault == DeviceFault::kNone) fault = finishBand(&runs[0], input, timeout_s, reason, report);
  for (size_t k = 0; k < n && fault == DeviceFault::kNone; ++k) {
    RunningBand& run = runs[k % 2];
    read_words.push_back(run.registers.resultWords());
    cycles.push_back(run.cycles);
    if (overlap && k + 1 < n) fault = startBand(prepare(k + 1), input, reason, report);
    if (fault == DeviceFault::kNone) fault = readBand(run, options, compact, evidence, disparity, reason, report);
    if (fault != DeviceFault::kNone || k + 1 == n) break;
    if (!overlap) fault = startBand(prepare(k + 1), input, reason, report);
    if (fault == DeviceFault::kNone) fault = finishBand(&runs[(k + 1) % 2], input, timeout_s, reason, report);
  }
  if (fault != DeviceFault::kNone) return fault;
  if (overlap) report->hidden_bus_words = hiddenBusWords(read_words, cycles);
  report->bands = static_cast<int>(n);
  return DeviceFault::kNone;
}

void FpgaDriver::upload(const Band& band, const BandRegisters& b, const Input& input, uint32_t sums[2]) {
  // The device is idle: the SRAM is ours. Each row is packed here and copied through the
  // checksums the device's sweeps will give (INPUT_CHECKSUM_*): in sweep order, the rows the
  // sweeps read twice at the band's edges summed twice.
  DeviceMemory m = link_->memory();
  const int W = b.width;
  const cv::Mat* images[2] = {input.left, input.right};
  const uint32_t bases[2] = {b.left_base, b.right_base};
  Fletcher32 input_sums[2];
  for (int v = 0; v < 2; ++v) packed_[v].resize(b.stride);
  for (int k = 0, packed = -1; k < b.sweeps(); ++k) {
    const int i = b.sweepRow(k);
    for (int v = 0; v < 2; ++v) {
      if (i == packed) {
        input_sums[v].add(packed_[v].data(), rowWords(W));
        continue;
      }
      packRow(images[v]->ptr<uint8_t>(band.input_first + i), W, packed_[v].data());
      input_sums[v].addCopying(packed_[v].data(), rowWords(W), m.sram + bases[v] + i * b.stride);
    }
    packed = i;
  }
  for (int v = 0; v < 2; ++v) sums[v] = input_sums[v].value();
}

void FpgaDriver::expectedInPlace(const Band& band, const BandRegisters& b, uint32_t sums[2]) const {
  // The same sweep order as upload(), each row's sum the camera interfaces' checksum of it.
  for (int v = 0; v < 2; ++v) {
    Fletcher32 sum;
    for (int k = 0; k < b.sweeps(); ++k) sum.addSummed(line_sums_[v][band.input_first + b.sweepRow(k)], rowWords(b.width));
    sums[v] = sum.value();
  }
}

DeviceFault FpgaDriver::startBand(RunningBand* run, const Input& input, std::string* reason, FrameReport* report) {
  const double started = threadCpuMs();
  DeviceMemory m = link_->memory();
  const BandRegisters& b = run->registers;
  if (input.frames) {
    expectedInPlace(run->band, b, run->expected_sums);
  } else {
    upload(run->band, b, input, run->expected_sums);
  }
  if (stale_interrupts_) link_->drainInterrupts();  // left by a run that outlived its timeout
  stale_interrupts_ = true;  // until this run ends as it should
  b.write(&m);
  run->frame_id = static_cast<uint16_t>((frame_number_ << 6) | run->index);
  m.write(reg::FRAME_ID, run->frame_id);
  deviceBarrier();
  // The last run's interrupt is acknowledged with this START (one CONTROL write a run).
  m.write(reg::CONTROL, bits::CONTROL_START | bits::CONTROL_IRQ_ENABLE | bits::CONTROL_IRQ_ACK);
  report->drive_cpu_ms += threadCpuMs() - started;
  if (!link_->notifyControlWrite()) {
    *reason = "nobody serves " + link_->name();
    return DeviceFault::kGone;
  }
  return DeviceFault::kNone;
}

DeviceFault FpgaDriver::finishBand(RunningBand* run, const Input& input, double timeout_s, std::string* reason,
                                   FrameReport* report) {
  const double started = threadCpuMs();
  DeviceMemory m = link_->memory();
  const BandRegisters& b = run->registers;
  const std::string index = std::to_string(run->index);
  switch (link_->waitInterrupt(timeout_s)) {
    case WaitResult::kInterrupt: break;
    case WaitResult::kTimeout:
      *reason = "band " + index + " did not finish within " + std::to_string(timeout_s) + " s";
      return DeviceFault::kTimeout;
    case WaitResult::kGone:
      *reason = link_->name() + " vanished during band " + index;
      return DeviceFault::kGone;
  }
  deviceBarrier();
  const uint16_t status = m.read(reg::STATUS);
  stale_interrupts_ = false;
  if (status & bits::STATUS_ERROR) {
    *reason = "the core refused band " + index + ": error code " +
              std::to_string((status & bits::STATUS_ERROR_CODE) >> bits::STATUS_ERROR_CODE_SHIFT);
    return DeviceFault::kDeviceError;
  }
  if (!(status & bits::STATUS_DONE)) {
    *reason = "interrupt without DONE in band " + index;
    return DeviceFault::kDeviceError;
  }
  if (m.read(reg::RESULT_FRAME_ID) != run->frame_id) {
    *reason = "results of FRAME_ID " + std::to_string(m.read(reg::RESULT_FRAME_ID)) + ", not " +
              std::to_string(run->frame_id);
    return DeviceFault::kFrameId;
  }
  if (m.read32(reg::INPUT_CHECKSUM_LEFT_LO) != run->expected_sums[0] ||
      m.read32(reg::INPUT_CHECKSUM_RIGHT_LO) != run->expected_sums[1]) {
    *reason = "band " + index + " was matched from input other than " +
              (input.frames ? "the cameras wrote" : "the host uploaded") + " (" +
              (m.read32(reg::INPUT_CHECKSUM_LEFT_LO) != run->expected_sums[0] ? "left" : "right") +
              " input checksum)";
    return DeviceFault::kInputChecksum;
  }
  // CYCLES as the timing model gives them (the RTL is within 2 % of it): anything far off is
  // not a core that ran this band.
  const uint32_t cycles = m.read32(reg::CYCLES_LO);
  const double modelled = static_cast<double>(runTiming(b).cycles);
  if (cycles < 0.75 * modelled || cycles > 1.25 * modelled) {
    *reason = "band " + index + " reports " + std::to_string(cycles) + " cycles; the timing model gives " +
              std::to_string(static_cast<uint64_t>(modelled));
    return DeviceFault::kImplausible;
  }
  // The results' checksum, read now: the next band may run while these are read back.
  run->result_checksum = m.read32(reg::RESULT_CHECKSUM_LO);
  run->cycles = cycles;
  report->cycles += cycles;
  report->bus_words += runTiming(b, limits::kParallelDisparities, input.frames == nullptr).bus_words;
  report->drive_cpu_ms += threadCpuMs() - started;
  return DeviceFault::kNone;
}

DeviceFault FpgaDriver::readBand(const RunningBand& run, const MatcherOptions& o, const CompactChecks* compact,
                                 MatchingEvidence* e, cv::Mat* disparity, std::string* reason, FrameReport* report) {
  const double reading = threadCpuMs();
  DeviceMemory m = link_->memory();
  const BandRegisters& b = run.registers;
  const Band& band = run.band;
  const int W = b.width;
  // Read back (the core is idle, or runs the next band into the other result region) a row at
  // a time, each word once and in address order, through the checksum into a row buffer, and
  // convert the row while it is in the cache. On a mismatch the evidence rows are wrong: the
  // frame is not used.
  const size_t row_words = static_cast<size_t>(W) * b.result_words;
  if (!compact) row_.resize(row_words);
  Fletcher32 sum;
  std::chrono::steady_clock::duration converting{};  // the conversions' share, by the clock
  bool plausible = true;
  for (int j = 0; j < band.output_rows; ++j) {
    const uint16_t* words = m.sram + b.result_base + result::wordOffset(j, 0, b.result_words, W, 0);
    if (compact) {
      // The words are the disparity row itself: read straight into it, then checked there.
      uint16_t* row = disparity->ptr<uint16_t>(band.output_first + j);
      sum.addCopying(words, row_words, row);
      plausible = plausible && checkCompactRow(row, W, b.window, b.min_disparity, b.range);
      continue;
    }
    sum.addCopying(words, row_words, row_.data());
    const auto converted = std::chrono::steady_clock::now();
    plausible = plausible && checkResultRow(row_.data(), W, b.window, b.min_disparity, b.range, b.prefilter,
                                            b.prefilter_cap, b.result_words);
    convertRow(row_.data(), band.output_first + j, W, o, e);
    converting += std::chrono::steady_clock::now() - converted;
  }
  report->convert_ms += std::chrono::duration<double, std::milli>(converting).count();
  report->read_back_cpu_ms += threadCpuMs() - reading;
  if (sum.value() != run.result_checksum) {
    *reason = "band " + std::to_string(run.index) + " read back with a checksum that is not the device's";
    return DeviceFault::kChecksum;
  }
  if (!plausible) {
    *reason = "band " + std::to_string(run.index) +
              " holds result words no correct core gives (fields out of range)";
    return DeviceFault::kImplausible;
  }
  return DeviceFault::kNone;
}

}  // namespace fpga
}  // namespace embedded_stereo
