#include "sad_core_model.h"

#include <algorithm>
#include <cstdlib>

namespace embedded_stereo {
namespace fpga {
namespace {

constexpr int kNone = result::kNoCost;  // a cost register that holds no candidate

int clampRow(int i, int rows) { return std::min(std::max(i, 0), rows - 1); }

// Fixed-size rings of rows, as the line buffers in block RAM.
struct RowRing {
  int* base;
  int rows, width;
  int* row(int i) const { return base + static_cast<size_t>(i % rows) * width; }
};

// Unpacks band row `i` of the image at `base` (two pixels a word, even column low byte),
// each word through `sum` as it is read.
void readRow(const uint16_t* sram, uint32_t base, int stride, int i, int width, int* out, Fletcher32* sum) {
  const uint16_t* words = sram + base + static_cast<uint32_t>(i) * stride;
  for (int x = 0; x < width; x += 2) {
    const uint16_t w = words[x / 2];
    sum->add(w);
    out[x] = w & 0xFF;
    if (x + 1 < width) out[x + 1] = w >> 8;
  }
}

// The compact mode's subpixel offset in 1/16 pixel: refineSubpixel() (core/subpixel.h) in
// integers. Rounding half away from zero of |num| / den is floor((2 |num| + den) / (2 den)),
// clamped to half a pixel (the quotient's own clamp to a pixel never binds after it).
int subpixelOffset(int method, int cost_minus, int cost, int cost_plus) {
  if (method == 0 || cost_minus == kNone || cost_plus == kNone) return 0;
  const int den = method == 1 ? 2 * std::max(cost_minus - cost, cost_plus - cost) : 2 * (cost_minus - 2 * cost + cost_plus);
  if (den <= 0) return 0;
  const int num = (cost_minus - cost_plus) * result::kCompactSubpixelScale;
  const int magnitude = std::min((2 * std::abs(num) + den) / (2 * den), result::kCompactSubpixelScale / 2);
  return num < 0 ? -magnitude : magnitude;
}

// The compact word of pixel x from its selector state and the row's right view: the checks of
// CHECKS, then the disparity in 1/16 pixel.
uint16_t compactWord(const BandRegisters& b, const Selector& s, const std::vector<int>& right_index, int x) {
  if (s.best < 0) return result::kCompactInvalid;
  const int d = b.min_disparity + s.best;
  if (b.checks & bits::CHECKS_LEFT_RIGHT) {
    const int view = right_index[x - d];  // x - d is a candidate column: inside the row
    if (view < 0 || std::abs(b.min_disparity + view - d) > b.lr_max_diff) return result::kCompactInvalid;
  }
  if ((b.checks & bits::CHECKS_UNIQUENESS) && s.second >= 0 &&
      static_cast<int64_t>(s.second_cost) * result::kUniquenessOne <
          static_cast<int64_t>(s.best_cost) * (result::kUniquenessOne + b.uniqueness_ratio)) {
    return result::kCompactInvalid;
  }
  if ((b.checks & bits::CHECKS_COST_THRESHOLDS) && (s.best_cost < b.cost_low || s.best_cost > b.cost_high)) {
    return result::kCompactInvalid;
  }
  const int method = (b.checks & bits::CHECKS_SUBPIXEL) >> bits::CHECKS_SUBPIXEL_SHIFT;
  const int value = d * result::kCompactSubpixelScale + subpixelOffset(method, s.cost_minus, s.best_cost, s.cost_plus);
  return static_cast<uint16_t>(static_cast<int16_t>(value));
}

}  // namespace

uint16_t checkBand(const BandRegisters& b) {
  if (b.window < limits::kMinWindow || b.window > limits::kMaxWindow || b.window % 2 == 0) {
    return error::BAD_WINDOW;
  }
  const int r = b.window / 2;
  if (b.width < b.window || b.width > limits::kMaxWidth || b.height < b.window ||
      b.stride < (b.width + 1) / 2 || b.output_rows < 1 || b.output_first_row < r ||
      b.output_first_row + b.output_rows > b.height - r) {
    return error::BAD_GEOMETRY;
  }
  if (b.range < 1 || b.range > limits::kMaxRange || b.min_disparity < limits::kMinMinDisparity ||
      b.min_disparity + b.range - 1 > limits::kMaxMaxDisparity) {
    return error::BAD_RANGE;
  }
  if (b.prefilter > 1 || (b.prefilter == 1 && (b.prefilter_cap < 1 || b.prefilter_cap > 63))) {
    return error::BAD_PREFILTER;
  }
  if (b.result_words != result::kWordsPerPixel && b.result_words != result::kWordsWithoutNeighbourCosts &&
      b.result_words != result::kCompactWords) {
    return error::BAD_RESULT_WORDS;
  }
  if (b.result_words == result::kCompactWords &&
      ((b.checks & ~(bits::CHECKS_LEFT_RIGHT | bits::CHECKS_UNIQUENESS | bits::CHECKS_COST_THRESHOLDS |
                     bits::CHECKS_SUBPIXEL)) != 0 ||
       ((b.checks & bits::CHECKS_SUBPIXEL) >> bits::CHECKS_SUBPIXEL_SHIFT) > 2 || b.lr_max_diff > 255 ||
       b.uniqueness_ratio > 10 * result::kUniquenessOne)) {
    return error::BAD_CHECKS;
  }
  // Inside the SRAM, and the results overlapping neither input band.
  const uint64_t in = b.inputWords(), out = b.resultWords();
  auto inside = [](uint64_t base, uint64_t words) { return base + words <= kSramWords; };
  auto apart = [](uint64_t a, uint64_t na, uint64_t c, uint64_t nc) { return a + na <= c || c + nc <= a; };
  if (!inside(b.left_base, in) || !inside(b.right_base, in) || !inside(b.result_base, out) ||
      !apart(b.result_base, out, b.left_base, in) || !apart(b.result_base, out, b.right_base, in)) {
    return error::BAD_MEMORY;
  }
  return error::NONE;
}

CoreChecksums runSadCore(const BandRegisters& b, uint16_t* sram, SadCoreScratch* s) {
  const int W = b.width, H = b.height, r = b.window / 2, window = b.window, D = b.range;
  const int dmin = b.min_disparity, cap = b.prefilter_cap;
  s->raw_rows.assign(static_cast<size_t>(2) * 3 * W, 0);
  s->filtered_rows.assign(static_cast<size_t>(2) * window * W, 0);
  s->column_sums.assign(static_cast<size_t>(D) * window, 0);
  s->window_sums.assign(D, 0);
  s->row_words.assign(static_cast<size_t>(W) * result::kWordsPerPixel, 0);
  s->right_cost.assign(W, kNone);
  s->right_index.assign(W, -1);
  s->selectors.resize(W);
  const RowRing raw[2] = {{s->raw_rows.data(), 3, W}, {s->raw_rows.data() + 3 * W, 3, W}};
  const RowRing line[2] = {{s->filtered_rows.data(), window, W},
                           {s->filtered_rows.data() + static_cast<size_t>(window) * W, window, W}};
  const uint32_t bases[2] = {b.left_base, b.right_base};

  // Row reader and prefilter: sweep k reads band row first - r - 1 + k (repeated at the band's
  // edges); filtered row i needs raw rows i-1, i, i+1, the last of them read by sweep
  // i + 2 - (first - r).
  Fletcher32 input_sums[2];
  int next_sweep = 0;
  int next_filtered = b.output_first_row - r;
  auto filterUpTo = [&](int last) {
    for (; next_filtered <= last; ++next_filtered) {
      const int i = next_filtered;
      for (; next_sweep <= i + 2 - (b.output_first_row - r); ++next_sweep) {
        const int source = b.sweepRow(next_sweep);
        for (int v = 0; v < 2; ++v) {
          readRow(sram, bases[v], b.stride, source, W, raw[v].row(source), &input_sums[v]);
        }
      }
      for (int v = 0; v < 2; ++v) {
        const int* above = raw[v].row(clampRow(i - 1, H));
        const int* row = raw[v].row(i);
        const int* below = raw[v].row(clampRow(i + 1, H));
        int* out = line[v].row(i);
        for (int x = 0; x < W; ++x) {
          if (b.prefilter == 0) {
            out[x] = row[x];
            continue;
          }
          const int xl = std::max(x - 1, 0), xh = std::min(x + 1, W - 1);
          const int g = (above[xh] - above[xl]) + 2 * (row[xh] - row[xl]) + (below[xh] - below[xl]);
          out[x] = std::min(std::max(g, -cap), cap) + cap;
        }
      }
    }
  };

  Fletcher32 checksum;  // of the result words, at the writer's port
  for (int j = 0; j < b.output_rows; ++j) {
    const int y = b.output_first_row + j;
    filterUpTo(y + r);
    // Rows of the window in the line buffers, oldest first.
    const int* L[32];
    const int* R[32];
    for (int t = 0; t < window; ++t) {
      L[t] = line[0].row(y - r + t);
      R[t] = line[1].row(y - r + t);
    }
    std::fill(s->column_sums.begin(), s->column_sums.end(), 0);
    std::fill(s->window_sums.begin(), s->window_sums.end(), 0);
    std::fill(s->right_cost.begin(), s->right_cost.end(), kNone);
    std::fill(s->right_index.begin(), s->right_index.end(), -1);
    std::fill(s->row_words.begin(), s->row_words.end(), 0);
    for (int x = 0; x < W; ++x) {
      uint16_t* words = &s->row_words[static_cast<size_t>(x) * result::kWordsPerPixel];
      words[result::BEST_COST] = words[result::SECOND_COST] = words[result::COST_MINUS] =
          words[result::COST_PLUS] = result::kNoCost;
    }
    // Column c enters the window; the window centred at x = c - r is complete once c >= 2r.
    for (int c = 0; c < W; ++c) {
      const int slot = c % window;
      for (int k = 0; k < D; ++k) {
        const int cr = c - (dmin + k);
        int column = 0;
        if (cr >= 0 && cr < W) {
          for (int t = 0; t < window; ++t) column += std::abs(L[t][c] - R[t][cr]);
        }
        int& history = s->column_sums[static_cast<size_t>(k) * window + slot];
        s->window_sums[k] += column - history;  // the column leaving is c - window
        history = column;
      }
      if (c < 2 * r) continue;
      const int x = c - r;
      if (x > W - 1 - r) continue;
      Selector& selector = s->selectors[x];
      selector = Selector();
      for (int k = 0; k < D; ++k) {
        const int xr = x - (dmin + k);
        const bool candidate = xr >= r && xr <= W - 1 - r;
        const int cost = candidate ? s->window_sums[k] : kNone;
        selector.feed(k, cost);
        if (candidate && cost < s->right_cost[xr]) {  // d in order: ties keep the smallest
          s->right_cost[xr] = cost;
          s->right_index[xr] = k;
        }
      }
      uint16_t* words = &s->row_words[static_cast<size_t>(x) * result::kWordsPerPixel];
      if (selector.best >= 0) {
        words[result::INDICES] = static_cast<uint16_t>(
            ((selector.best + 1) << result::INDICES_BEST_INDEX_SHIFT) |
            (selector.second >= 0 ? (selector.second + 1) << result::INDICES_SECOND_INDEX_SHIFT : 0));
        words[result::BEST_COST] = static_cast<uint16_t>(selector.best_cost);
        words[result::SECOND_COST] = static_cast<uint16_t>(selector.second_cost);
        words[result::COST_MINUS] = static_cast<uint16_t>(selector.cost_minus);
        words[result::COST_PLUS] = static_cast<uint16_t>(selector.cost_plus);
        // the minimum-SAD thresholds: two comparators on the best cost (thesis 6.6)
        words[result::RIGHT] = static_cast<uint16_t>((selector.best_cost < b.cost_low ? result::RIGHT_BELOW_LOW : 0) |
                                                     (selector.best_cost > b.cost_high ? result::RIGHT_ABOVE_HIGH : 0));
      }
    }
    for (int x = 0; x < W; ++x) {
      if (s->right_index[x] >= 0) {
        s->row_words[static_cast<size_t>(x) * result::kWordsPerPixel + result::RIGHT] |=
            static_cast<uint16_t>((s->right_index[x] + 1) << result::RIGHT_RIGHT_INDEX_SHIFT);
      }
    }
    // The compact mode: each pixel's checks against the complete right view of the row, one
    // plane of words.
    if (b.result_words == result::kCompactWords) {
      uint16_t* out = sram + b.result_base + result::wordOffset(j, 0, 1, W, 0);
      for (int x = 0; x < W; ++x) {
        const bool pixel = x >= r && x <= W - 1 - r;
        const uint16_t word = pixel ? compactWord(b, s->selectors[x], s->right_index, x) : result::kCompactInvalid;
        checksum.add(word);
        out[x] = word;
      }
      continue;
    }
    // The writer: the row's words to the row's planes in SRAM, in address order, each through
    // the checksum unit on the writer's port as it goes out (what the SRAM holds afterwards is
    // not read again: a word changed there later is the host's checksum mismatch).
    for (int k = 0; k < b.result_words; ++k) {
      uint16_t* out = sram + b.result_base + result::wordOffset(j, k, b.result_words, W, 0);
      for (int x = 0; x < W; ++x) {
        const uint16_t word = s->row_words[static_cast<size_t>(x) * result::kWordsPerPixel + k];
        checksum.add(word);
        out[x] = word;
      }
    }
  }
  CoreChecksums sums;
  sums.result = checksum.value();
  sums.input_left = input_sums[0].value();
  sums.input_right = input_sums[1].value();
  return sums;
}

}  // namespace fpga
}  // namespace embedded_stereo
