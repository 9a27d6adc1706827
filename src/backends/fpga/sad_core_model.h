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
//   compact      -> RESULT_WORDS 1: per pixel the checks of CHECKS (left-right against the
//                   row's right view, uniqueness, the thresholds) and the subpixel disparity
//                   in integers, one word;
//   writer       -> six result words a pixel (embedded_stereo/hw/fpga_interface.h), a row
//                   at a time, and their Fletcher-32 as they go out (the RTL's unit on the writer's port).
#pragma once

#include <cstdint>
#include <vector>

#include "device_memory.h"

namespace embedded_stereo {
namespace fpga {

// The selector: the costs of one pixel arrive in order of disparity index k; it keeps the
// best (ties: smallest k), the costs at best-1 and best+1, and the second best outside
// best +-1 (ties: smallest k). Why this state is enough: when a new best arrives at k >= b+2,
// the old best b is the smallest cost seen so far (and the first index with it), so it is
// the new second best; when it arrives at k = b+1, the old best is excluded and b-1, no
// longer next to the best, competes with the old second best.
struct Selector {
  int best = -1, best_cost = result::kNoCost, cost_minus = result::kNoCost, cost_plus = result::kNoCost;
  int second = -1, second_cost = result::kNoCost;
  int last = result::kNoCost;  // cost at k-1

  void feed(int k, int cost) {
    if (cost != result::kNoCost && (best < 0 || cost < best_cost)) {
      if (best >= 0) {
        if (best == k - 1) {
          if (cost_minus != result::kNoCost && (second < 0 || cost_minus < second_cost ||
                                      (cost_minus == second_cost && best - 1 < second))) {
            second = best - 1;
            second_cost = cost_minus;
          }
        } else {
          second = best;
          second_cost = best_cost;
        }
      }
      cost_minus = last;
      best = k;
      best_cost = cost;
      cost_plus = result::kNoCost;
    } else if (best >= 0 && k == best + 1) {
      cost_plus = cost;
    } else if (best >= 0 && cost != result::kNoCost && (second < 0 || cost < second_cost)) {
      second = k;
      second_cost = cost;
    }
    last = cost;
  }
};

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
  std::vector<Selector> selectors;           // each pixel's selector state of the row (compact mode)
};
CoreChecksums runSadCore(const BandRegisters& band, uint16_t* sram, SadCoreScratch* scratch);

}  // namespace fpga
}  // namespace embedded_stereo
