// The host driver of the FPGA device: the same code for a board (uio:), the emulator
// process (shm:) and the in-process model: open and probe it, cut a frame into row bands that
// fit its SRAM, upload them, run them, check and read back the results into the
// MatchingEvidence the CPU backend produces.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "device_link.h"
#include "embedded_stereo/core/confidence_options.h"
#include "embedded_stereo/core/matcher_options.h"
#include "embedded_stereo/core/matching_evidence.h"

namespace embedded_stereo {
namespace fpga {

// One band of a frame, in image rows: rows [input_first, input_first + input_rows) go to the
// device, results come back for [output_first, output_first + output_rows).
struct Band {
  int input_first = 0, input_rows = 0;
  int output_first = 0, output_rows = 0;
};

// Bands, of equal size but the last, covering the rows whose window lies inside a
// width x height image, each small enough that both inputs and its results fit the SRAM;
// the inputs overlap by the window (and the prefilter's row above and below), the results
// `result_words` words a pixel, all within SRAM words [0, sram_words) (the camera interfaces'
// frame buffers above CAMERA_BASE are not the core's while CAMERA_BUFFERS > 0). Empty if the
// image has no such row or no band fits.
std::vector<Band> planBands(int width, int height, int window, bool prefilter, int result_words,
                            uint32_t sram_words = kSramWords);
// RESULT_WORDS for `options`: the neighbour costs only for subpixel refinement.
int resultWordsFor(const MatcherOptions& options);
// A compact word row (one plane) plausible: every word the invalid code or a disparity in
// 1/16 pixel within half a pixel of [min_disparity, min_disparity + range - 1], none at a
// pixel whose window leaves the row.
bool checkCompactRow(const uint16_t* words, int width, int window, int min_disparity, int range);
// The bands of a frame matched with `options`.
std::vector<Band> planBands(int width, int height, const MatcherOptions& options, uint32_t sram_words = kSramWords);
// The same for a frame matched where it lies (a camera pair in the frame buffers): only the
// results take the core's `sram_words`. With `overlap`, two result regions of half of them
// and bands of at most overlapBandRows() (timing_model.h) output rows.
std::vector<Band> planBandsInPlace(int width, int height, int window, bool prefilter, int result_words,
                                   uint32_t sram_words, bool overlap = false);
// The SRAM words [0, n) the core may use now: below the camera interfaces' frame buffers
// while they have any (CAMERA_BUFFERS > 0), else all of it.
uint32_t coreSramWords(const DeviceMemory& memory);
// Most bands a frame may have (the band index's bits in FRAME_ID).
constexpr int kMaxBands = 1 << 6;

// The subpixel disparities of a result row: refineSubpixel() (core/subpixel.h) of each pixel
// with `method` (not kOff), from the best disparity and cost (evidence) and the result words
// of the costs at best - 1 and best + 1 (kNoCost: none); invalid where `best` is.
void refineSubpixelRow(const int16_t* best, const Cost* best_cost, const uint16_t* minus, const uint16_t* plus,
                       Subpixel method, int16_t* disparity, int n);

// Whether a result row's words (RESULT_WORDS planes of `width` words, as read back) are what
// a correct core gives for a band of `width` columns with these geometry registers: each index
// field within RANGE and naming a candidate (the pixel's and the matched column's windows
// inside the row), a best wherever a second best or right view is, costs within the
// window's largest sum, the best no larger than the second best and the neighbour costs.
// Anything else (a lying device) would send the evidence's disparities outside the image.
bool checkResultRow(const uint16_t* words, int width, int window, int min_disparity, int range, int prefilter,
                    int prefilter_cap, int result_words);

// The checks of the compact mode (RESULT_WORDS 1) with the host's parameters: the confidence
// filter's left-right check, uniqueness check and cost thresholds (per window pixel, as
// ConfidenceOptions has them), and the subpixel method of the matcher options.
struct CompactChecks {
  bool left_right = false;
  int left_right_max_diff = 1;
  bool uniqueness = false;
  double uniqueness_ratio = 0.2;
  bool cost_thresholds = false;
  double cost_low = 0.0, cost_high = 255.0;
};
// The compact mode's part of the confidence filter's options.
CompactChecks compactChecksOf(const ConfidenceOptions& options);
// Whether the device can run `checks` (the parameters within its registers' ranges).
bool compactChecksFit(const CompactChecks& checks);
// The band registers CHECKS, LR_MAX_DIFF, UNIQUENESS_RATIO, COST_LOW and COST_HIGH for
// `checks` (the cost thresholds as CostThresholdCheck turns them into window costs).
void setCompactRegisters(const CompactChecks& checks, Subpixel subpixel, int window_size, BandRegisters* band);

// The registers of `band` of a frame `width` pixels wide matched with `options`: the left
// input at SRAM word 0, the right one after it, the results after both; the compact mode's
// with `compact` (null: the evidence mode). With `frames`, the inputs are the band's rows of
// that pair where it lies and the results at word 0.
BandRegisters bandRegisters(const Band& band, int width, const MatcherOptions& options, const CompactChecks* compact,
                            const FramePair* frames = nullptr);

// What went wrong with the device during a frame.
enum class DeviceFault {
  kNone,
  kTimeout,      // no interrupt within the timeout (a hung core)
  kDeviceError,  // the core refused or failed the run (STATUS.ERROR)
  kFrameId,      // the results are of another run
  kChecksum,     // the results read back do not match the device's checksum
  kGone,         // nobody serves the device any more
  kInputChecksum,  // the device matched input other than the host uploaded (INPUT_CHECKSUM_*)
  kImplausible,    // result words or CYCLES no correct core gives (out-of-range fields, ...)
  kVerification,   // pixels recomputed on the host differ from the device's (FpgaBackend)
};
constexpr int kDeviceFaultKinds = 9;
const char* toString(DeviceFault fault);

// Device time of a frame, from the device's CYCLES and the bus transfers of the host.
struct FrameReport {
  int bands = 0;
  uint64_t cycles = 0;     // logic cycles, all bands
  uint64_t bus_words = 0;  // 16-bit CPU bus accesses
  uint64_t hidden_bus_words = 0;  // of them, those carried while the next band ran (the overlap)
  // CPU time of the calling thread: driving the device (packing and uploading the bands,
  // registers, waiting for the interrupt), and reading the results back (through the
  // checksum, converted into the evidence planes, subpixel refinement included); of the
  // latter, the time converting (by the monotonic clock around each row's conversion).
  double drive_cpu_ms = 0, read_back_cpu_ms = 0, convert_ms = 0;
  double modelledSeconds() const;
};

// CPU time of the calling thread, ms.
double threadCpuMs();

class FpgaDriver {
 public:
  // Opens the device named by `device` (device_link.h) and probes it: identity, version and
  // limits as this driver was built for, and a RESET it acknowledges within `timeout_s`.
  Status open(const std::string& device, double timeout_s);
  // The same on a link already open (a camera driver's: one device for both).
  Status open(std::shared_ptr<DeviceLink> link, double timeout_s);
  void close() { link_.reset(); }
  bool isOpen() const { return link_ != nullptr; }
  std::string deviceName() const { return link_ ? link_->name() : ""; }

  // Aborts any run; false if the device does not acknowledge within `timeout_s`.
  bool reset(double timeout_s);

  // Matches 8-bit grey images (not prefiltered: the device applies options.prefilter) of the
  // same size, width within limits::kMaxWidth, into every plane of `evidence` but texture
  // and the small-window disparity. Each band must end within `timeout_s`. On a fault,
  // returns it (and `reason`); `evidence` is then incomplete. The device is not trusted:
  // its input checksums must be those of the upload, and its result words and CYCLES what a
  // correct core can give (checkResultRow()), whatever it wrote.
  DeviceFault match(const cv::Mat& left, const cv::Mat& right, const MatcherOptions& options,
                    double timeout_s, MatchingEvidence* evidence, std::string* reason, FrameReport* report);
  // The compact mode (the device must have CAPABILITIES.COMPACT, compactChecks() true): the
  // disparity after `checks`, CV_16SC1 in 1/kSubpixelScale pixel (kInvalidDisparity16 where
  // invalid), one word a pixel read back. The same faults as match().
  DeviceFault matchCompact(const cv::Mat& left, const cv::Mat& right, const MatcherOptions& options,
                           const CompactChecks& checks, double timeout_s, cv::Mat* disparity, std::string* reason,
                           FrameReport* report);
  // The compact mode on a pair where the camera interfaces wrote it (held by the camera
  // driver on the same device: FpgaCamera::holdPair()): nothing uploaded; each band's input
  // checksums must be what the camera interfaces' line checksums give for the rows its sweeps
  // read (kInputChecksum otherwise: the SRAM no longer holds what the cameras wrote). The
  // report's bus words: the line checksums, the registers and the results.
  DeviceFault matchCompactInPlace(const FramePair& frames, const MatcherOptions& options, const CompactChecks& checks,
                                  double timeout_s, cv::Mat* disparity, std::string* reason, FrameReport* report);
  // Whether the open device has the compact mode; the overlap (CAPABILITIES.OVERLAP: a pair
  // matched in place has band k read back while band k + 1 runs).
  bool hasCompactMode() const { return compact_; }
  bool hasOverlap() const { return overlap_; }

 private:
  // What a frame is matched from: host images to upload, or a pair in the frame buffers.
  struct Input {
    const cv::Mat* left = nullptr;
    const cv::Mat* right = nullptr;
    const FramePair* frames = nullptr;
    int width() const { return frames ? frames->width : left->cols; }
    int height() const { return frames ? frames->height : left->rows; }
  };
  // The frame's bands, each through runBand(); `compact` null: the evidence mode.
  DeviceFault runFrame(const Input& input, const MatcherOptions& options, const CompactChecks* compact,
                       double timeout_s, MatchingEvidence* evidence, cv::Mat* disparity, std::string* reason,
                       FrameReport* report);
  // A band on its way through the device.
  struct RunningBand {
    Band band;
    int index = 0;
    BandRegisters registers;
    uint16_t frame_id = 0;
    uint32_t expected_sums[2] = {0, 0};  // INPUT_CHECKSUM_* a core that read the band's input gives
    uint32_t result_checksum = 0;        // the device's RESULT_CHECKSUM, read when it ended
    uint64_t cycles = 0;
  };
  // Its input uploaded (or its checksums expected), its registers and START.
  DeviceFault startBand(RunningBand* run, const Input& input, std::string* reason, FrameReport* report);
  // Its interrupt waited for, STATUS, FRAME_ID, the input checksums and CYCLES checked.
  DeviceFault finishBand(RunningBand* run, const Input& input, double timeout_s, std::string* reason,
                         FrameReport* report);
  // Its results read back (through the checksum, checked, converted).
  DeviceFault readBand(const RunningBand& run, const MatcherOptions& options, const CompactChecks* compact,
                       MatchingEvidence* evidence, cv::Mat* disparity, std::string* reason, FrameReport* report);
  // Uploads the band's rows of `input`'s images, summed as the sweeps will sum them.
  void upload(const Band& band, const BandRegisters& b, const Input& input, uint32_t sums[2]);
  // What the sweeps of a band of `frames` will sum, from the line checksums (line_sums_).
  void expectedInPlace(const Band& band, const BandRegisters& b, uint32_t sums[2]) const;

  std::shared_ptr<DeviceLink> link_;
  uint16_t frame_number_ = 0;
  bool stale_interrupts_ = true;  // an interrupt may be pending from an earlier run
  bool compact_ = false;          // CAPABILITIES.COMPACT of the open device
  bool overlap_ = false;          // CAPABILITIES.OVERLAP
  std::vector<uint16_t> row_;  // a result row's words, read back
  std::vector<uint16_t> packed_[2];  // an input row of each image, packed for the upload
  std::vector<uint32_t> line_sums_[2];  // the line checksums of a pair matched in place
  std::vector<uint64_t> overlap_words_, overlap_cycles_;  // each band's result words and CYCLES, a frame
};

}  // namespace fpga
}  // namespace embedded_stereo
