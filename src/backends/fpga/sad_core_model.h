// The device model of the SAD core: what the FPGA logic computes for one band, written the
// way the hardware works (an implementation of its own, never a call into the CPU matcher,
// so that the bit-exact tests compare two independent implementations).
//
// Pipeline, as in hw/rtl (issue 10) and docs/fpga_interface.md:
//   row reader   -> one sweep a row, in order: band row OUTPUT_FIRST_ROW - r - 1 + k clamped to
//                   the band (the first and last rows read twice at the band's edges); unpacks
//                   two 8-bit pixels a word, each image's words through a Fletcher-32 of its
//                   own (INPUT_CHECKSUM_LEFT and _RIGHT: the checksums of what was matched);
//   prefilter    -> x-Sobel on a 3-row line buffer (rows and columns repeated at the band's
//                   edges), clamped to +-cap and offset by cap, or the pixels as they are;
//   line buffers -> the last `window` prefiltered rows of each image;
//   SAD lanes    -> per column c and disparity d the column sum over the window rows
//                   sum_j |L(c, y+j) - R(c-d, y+j)| (zero where c-d leaves the row), then the
//                   window sum as a running sum over columns (thesis eq. 5.2 along the row);
//   selector     -> per pixel, the costs of d = min .. max in order through a comparator
//                   with the state (best, its neighbours' costs, second best outside best
//                   +-1): ties go to the smallest d;
//   right view   -> comparators per right column x_r over cost(x_r + d, d), d in order;
//   thresholds   -> the best cost against COST_LOW and COST_HIGH (flags in result word 1);
//   writer       -> six result words a pixel (embedded_stereo/hw/fpga_interface.h), a row
//                   at a time, and their Fletcher-32 as they go out (the RTL's unit on the writer's port).
#pragma once

#include <cstdint>
#include <vector>

#include "device_memory.h"

namespace embedded_stereo {
namespace fpga {

// Why the core refuses a run (error::NONE if it can run): the device's own limits.
uint16_t checkBand(const BandRegisters& band);

// The checksums a run leaves in its registers.
struct CoreChecksums {
  uint32_t result = 0;                     // RESULT_CHECKSUM: the result words in address order
  uint32_t input_left = 0, input_right = 0;  // INPUT_CHECKSUM_LEFT / _RIGHT: the words the sweeps read
};

// Runs the core on a band that checkBand() accepted: reads the band's rows from `sram`,
// writes the results there and returns their checksums. `scratch` holds the line buffers
// between calls (no allocation once sized).
struct SadCoreScratch {
  std::vector<int> raw_rows, filtered_rows;  // ring buffers, 3 and `window` rows per image
  std::vector<int> column_sums;             // window ring of column sums per disparity
  std::vector<int> window_sums;             // running window sum per disparity
  std::vector<uint16_t> row_words;          // the result words of one row
  std::vector<int> right_cost, right_index; // right-view comparators per right column
};
CoreChecksums runSadCore(const BandRegisters& band, uint16_t* sram, SadCoreScratch* scratch);

}  // namespace fpga
}  // namespace embedded_stereo
