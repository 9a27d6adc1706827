// Interface between CostVolumeMatcher and its SIMD kernels (census transform, per-pixel costs,
// window sums, semi-global paths, winner-take-all). Each cost_volume_kernel_<isa>.cpp compiles
// cost_volume_kernel_impl.h for one instruction set; the matcher takes the set of the SAD
// kernels chosen at run time (KernelSet::cost_volume). No intrinsics in this header.
#pragma once

#include <cstdint>
#include <vector>

#include <opencv2/core.hpp>

#include "embedded_stereo/core/matcher_options.h"
#include "embedded_stereo/core/matching_evidence.h"

namespace embedded_stereo {
namespace simd {

// Semi-global paths of one pass, relative to its scan direction (sx, sy): the predecessor of
// pixel (x, y) on each path.
enum PassPath : unsigned {
  kPathAlongRow = 1,     // (x - sx, y)
  kPathAcrossRows = 2,   // (x, y - sy)
  kPathDiagonalA = 4,    // (x - sx, y - sy)
  kPathDiagonalB = 8,    // (x + sx, y - sy)
};

// What a pass does with the summed costs of each of its rows.
enum class PassOutput {
  kStore,   // into `volume` (row y at volume + y * width * padded_range)
  kWta,     // winner-take-all into `out`
  kAddWta,  // plus the row of `add_volume`, then winner-take-all into `out`
};

// Geometry and inputs shared by every pass of one frame.
struct CostVolumeFrame {
  const cv::Mat* left_filtered = nullptr;   // CV_8UC1 prefiltered left (SAD cost), or null
  const cv::Mat* right_padded = nullptr;    // CV_8UC1 prefiltered right, column x at x + right_pad
  const std::vector<cv::Mat>* left_census = nullptr;   // byte planes of the census codes (CV_8UC1)
  const std::vector<cv::Mat>* right_census = nullptr;  // padded like right_padded
  const cv::Mat* grey = nullptr;            // CV_8UC1 unfiltered left (the P2 gradient)
  int width = 0, height = 0;
  int radius = 0;                           // window_size / 2
  int margin_x = 0, margin_y = 0;           // candidate pixels: [margin, size - 1 - margin]
  int right_pad = 0;
  int min_disparity = 0, range = 0, padded_range = 0;
  int invalid_cost = 0;                     // cost of a disparity not searched at a pixel
  int p1 = 0;
  const uint16_t* p2_of_gradient = nullptr;  // P2 for |grey step| 0..255
  Subpixel subpixel = Subpixel::kOff;
  MatchingEvidence* out = nullptr;
  int right_offset = 0;                     // right-view buffer index = x_r + right_offset
};

// One pass: centre rows from y_first to y_last (inclusive) stepping sy, columns stepping sx.
struct CostVolumePass {
  int sx = 1, sy = 1;
  unsigned paths = 0;                       // PassPath bits; 0 = window aggregation only
  int y_first = 0, y_last = 0;
  PassOutput output = PassOutput::kWta;
  uint16_t* volume = nullptr;
  const uint16_t* add_volume = nullptr;
};

// Scratch memory of one pass (or one stripe), lanes of uint16; sizes in the matcher.
struct CostVolumeBuffers {
  uint16_t* pixel_rows = nullptr;    // window_size rows of width * padded_range pixel costs
  uint16_t* column_sums = nullptr;   // width * padded_range
  uint16_t* cost_row = nullptr;      // width * padded_range: window sums of the centre row
  uint16_t* sum_row = nullptr;       // width * padded_range: summed path costs
  uint16_t* path_rows[2][3] = {};    // [previous/current][across, diagonal A, diagonal B]:
                                     // (width + 2) * path_stride, column x at x + 1
  uint16_t* path_mins[2][3] = {};    // (width + 2): the minimum over lanes of each column
  uint16_t* along_row[2] = {};       // path_stride each: the along-row path, ping-pong
  int path_stride = 0;               // padded_range + 2 * lanes: guard lanes of 0xFFFF each side
  int path_offset = 0;               // lane 0 of a column's path costs
  uint16_t* right_cost = nullptr;    // right_length lanes
  uint16_t* right_index = nullptr;
  int right_length = 0;
};

struct CostVolumeKernels {
  int lanes;  // uint16 lanes of a cost vector (padded_range is a multiple of twice this)
  // Census codes of an 8-bit image as byte planes of `cols` columns (bit k of the code:
  // neighbour k of the window in raster order, centre skipped, darker than the centre); column
  // x of plane b at x + pad. Codes of pixels whose window leaves the image, and the padding,
  // are not written (zero after allocation; no searched disparity reads them).
  void (*census)(const cv::Mat& grey, int census_width, int census_height, int pad, int cols,
                 std::vector<cv::Mat>* planes);
  void (*run_pass)(const CostVolumeFrame& frame, const CostVolumePass& pass,
                   const CostVolumeBuffers& buffers);
  // Winner-take-all of rows [y0, y1) of volume_a + volume_b.
  void (*combine_wta)(const CostVolumeFrame& frame, const uint16_t* volume_a,
                      const uint16_t* volume_b, int y0, int y1, const CostVolumeBuffers& buffers);
};

const CostVolumeKernels& baselineCostVolumeKernels();
#ifdef EMBEDDED_STEREO_HAVE_AVX2_KERNEL
const CostVolumeKernels& avx2CostVolumeKernels();
#endif

}  // namespace simd
}  // namespace embedded_stereo
