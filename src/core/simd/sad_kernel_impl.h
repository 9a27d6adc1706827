// SAD stripe kernel written once with OpenCV universal intrinsics; included by each
// sad_kernel_<isa>.cpp inside its own namespace after <opencv2/core/hal/intrin.hpp>.
//
// Layout: lane j of a cost vector holds disparity d = max_disparity - j. With this reversed
// order the right-image pixels x - d of consecutive lanes are consecutive in memory, and so are
// the right-view cells x_r = x - d they vote for; both become plain vector loads and stores.
//
// Running sums (thesis eq. 5.2): column_sums[x][j] holds the SAD of one image column over the
// window's rows and moves down one row by adding the entering row and subtracting the leaving
// one; window_sums[j] moves right one column the same way. Arithmetic wraps modulo the lane
// width; every true sum fits, so wrapped intermediates come out exact.
//
// (No include guard: included once per instruction set.)

#if defined(__GNUC__) || defined(__clang__)
#define EMBEDDED_STEREO_NOINLINE __attribute__((noinline))
#define EMBEDDED_STEREO_INLINE inline __attribute__((always_inline))
#else
#define EMBEDDED_STEREO_NOINLINE
#define EMBEDDED_STEREO_INLINE inline
#endif

template <typename V>
struct LaneOps;

// Costs in uint16 lanes over 8-bit pixels: a pixel vector (v_uint8) holds two cost vectors.
template <>
struct LaneOps<cv::v_uint16> {
  using Lane = uint16_t;
  using Pixel = uint8_t;
  using PixelVec = cv::v_uint8;
  static constexpr Lane kMax = 0xFFFF;
  static cv::v_uint16 all(int v) { return cv::vx_setall_u16(static_cast<Lane>(v)); }
  static PixelVec allPixels(Pixel v) { return cv::vx_setall_u8(v); }
  static cv::v_uint16 add(const cv::v_uint16& a, const cv::v_uint16& b) { return cv::v_add_wrap(a, b); }
  static cv::v_uint16 sub(const cv::v_uint16& a, const cv::v_uint16& b) { return cv::v_sub_wrap(a, b); }
  // Horizontal minimum; with SSE4.1 one phminposuw instead of a shuffle ladder.
  static Lane reduceMin(const cv::v_uint16& v) {
#if CV_SIMD256
    const __m128i m = _mm_min_epu16(_mm256_castsi256_si128(v.val), _mm256_extracti128_si256(v.val, 1));
    return static_cast<Lane>(_mm_cvtsi128_si32(_mm_minpos_epu16(m)));
#elif CV_SSE4_1
    return static_cast<Lane>(_mm_cvtsi128_si32(_mm_minpos_epu16(v.val)));
#else
    return cv::v_reduce_min(v);
#endif
  }

  // Argmin keys: cost << 16 | (0xFFFF - index), so that the smallest key is the lowest cost and,
  // among equal costs, the highest index. The 16 lanes land in two uint32 vectors, in an order
  // the callers do not rely on (only minima are taken).
  static constexpr bool kHasKeys = true;
  static void keys(const cv::v_uint16& cost, const cv::v_uint16& index, cv::v_uint32* lo, cv::v_uint32* hi) {
    const cv::v_uint16 inverted = cv::v_sub_wrap(all(kMax), index);
#if CV_SIMD256
    lo->val = _mm256_unpacklo_epi16(inverted.val, cost.val);
    hi->val = _mm256_unpackhi_epi16(inverted.val, cost.val);
#elif CV_SSE2
    lo->val = _mm_unpacklo_epi16(inverted.val, cost.val);
    hi->val = _mm_unpackhi_epi16(inverted.val, cost.val);
#else
    cv::v_uint16 a, b;
    cv::v_zip(inverted, cost, a, b);
    *lo = cv::v_reinterpret_as_u32(a);
    *hi = cv::v_reinterpret_as_u32(b);
#endif
  }
  // The minimum key in every lane (a butterfly: no trip through a scalar register).
  static cv::v_uint32 broadcastMin(const cv::v_uint32& v) {
#if CV_SIMD256
    __m256i m = _mm256_min_epu32(v.val, _mm256_permute2x128_si256(v.val, v.val, 1));
    m = _mm256_min_epu32(m, _mm256_shuffle_epi32(m, 0x4E));
    return cv::v_uint32(_mm256_min_epu32(m, _mm256_shuffle_epi32(m, 0xB1)));
#elif CV_SSE4_1
    const __m128i m = _mm_min_epu32(v.val, _mm_shuffle_epi32(v.val, 0x4E));
    return cv::v_uint32(_mm_min_epu32(m, _mm_shuffle_epi32(m, 0xB1)));
#else
    return cv::vx_setall_u32(cv::v_reduce_min(v));
#endif
  }
};

// Costs in uint32 lanes over 16-bit pixels (mono16, or 8-bit data widened for big windows).
template <>
struct LaneOps<cv::v_uint32> {
  using Lane = uint32_t;
  using Pixel = uint16_t;
  using PixelVec = cv::v_uint16;
  static constexpr Lane kMax = 0xFFFFFFFFu;
  static cv::v_uint32 all(int v) { return cv::vx_setall_u32(static_cast<Lane>(v)); }
  static PixelVec allPixels(Pixel v) { return cv::vx_setall_u16(v); }
  static cv::v_uint32 add(const cv::v_uint32& a, const cv::v_uint32& b) { return a + b; }
  static cv::v_uint32 sub(const cv::v_uint32& a, const cv::v_uint32& b) { return a - b; }
  static Lane reduceMin(const cv::v_uint32& v) { return cv::v_reduce_min(v); }
  static constexpr bool kHasKeys = false;  // costs use all 32 bits: no room for an index
};

// Per-lane best and second-best cost (ties: the later, i.e. higher, lane) over cost blocks;
// `start` vectors hold the first lane index of the block each came from.
template <typename V>
struct TopTwo {
  V cost1, start1, cost2, start2;

  // (Unsigned "<=" is written as min(a, b) == a: two instructions instead of five on x86.)
  void add(const V& cost, const V& start) {
    const V min1 = cv::v_min(cost1, cost);
    const V min2 = cv::v_min(cost2, cost);
    const V le1 = min1 == cost;
    const V le2 = min2 == cost;
    cost2 = cv::v_select(le1, cost1, min2);
    start2 = cv::v_select(le1, start1, cv::v_select(le2, start, start2));
    cost1 = min1;
    start1 = cv::v_select(le1, start, start1);
  }
};

// Minimum searches over the lanes of cost vectors, shared by the SAD and cost-volume kernels.
// `iota` holds the lane numbers 0 .. nlanes - 1.
template <typename V>
struct LaneSearch {
  using Ops = LaneOps<V>;
  using Lane = typename Ops::Lane;
  V iota;

  LaneSearch() {
    Lane lanes[V::nlanes];
    for (int i = 0; i < V::nlanes; ++i) lanes[i] = static_cast<Lane>(i);
    iota = cv::vx_load(lanes);
  }

  // Lowest cost over lanes, ties to the highest lane index; -1 if every lane is kMax.
  // (The index search is a minimum over inverted indices: unsigned minimum reductions are the
  // cheap ones on x86.)
  int argmin(const V& cost, const V& index, Lane* min_out) const {
    if constexpr (Ops::kHasKeys) {
      cv::v_uint32 lo, hi;
      Ops::keys(cost, index, &lo, &hi);
      return fromKey(cv::v_reduce_min(cv::v_min(lo, hi)), min_out);
    }
    const Lane m = Ops::reduceMin(cost);
    *min_out = m;
    if (m == Ops::kMax) return -1;
    const V vmax = Ops::all(Ops::kMax);
    const Lane inverted = Ops::reduceMin(cv::v_select(cost == Ops::all(m), Ops::sub(vmax, index), vmax));
    return static_cast<int>(Ops::kMax - inverted);
  }

  // Index of an argmin key, -1 if its cost is kMax (no candidate); *min_out = its cost.
  static int fromKey(uint32_t key, Lane* min_out) {
    *min_out = static_cast<Lane>(key >> 16);
    return *min_out == Ops::kMax ? -1 : static_cast<int>(0xFFFFu - (key & 0xFFFFu));
  }

  // Best and second best (outside best +-1) over the lanes of `top`; returns the best index
  // or -1, and sets j2 to the second's index or -1.
  int bestTwo(const TopTwo<V>& top, Lane* best_cost, int* j2, Lane* second_cost) const {
    const V index1 = Ops::add(top.start1, iota);
    if constexpr (Ops::kHasKeys) {
      // The best key stays in vector lanes for the exclusion test, so the second search does
      // not wait for a scalar round trip.
      cv::v_uint32 k1lo, k1hi, k2lo, k2hi;
      Ops::keys(top.cost1, index1, &k1lo, &k1hi);
      const cv::v_uint32 best = Ops::broadcastMin(cv::v_min(k1lo, k1hi));
      const int jb = fromKey(best.get0(), best_cost);
      if (jb < 0) return -1;
      Ops::keys(top.cost2, Ops::add(top.start2, iota), &k2lo, &k2hi);
      // A lane is excluded when its own best is within one index of jb: the low (inverted
      // index) halves of the keys then differ by -1, 0 or 1.
      const cv::v_uint32 one = cv::vx_setall_u32(1), two = cv::vx_setall_u32(2);
      const cv::v_uint32 low = cv::vx_setall_u32(0xFFFFu);
      const cv::v_uint32 t_lo = (k1lo - best + one) & low, t_hi = (k1hi - best + one) & low;
      const cv::v_uint32 c_lo = cv::v_select(cv::v_min(t_lo, two) == t_lo, k2lo, k1lo);
      const cv::v_uint32 c_hi = cv::v_select(cv::v_min(t_hi, two) == t_hi, k2hi, k1hi);
      *j2 = fromKey(cv::v_reduce_min(cv::v_min(c_lo, c_hi)), second_cost);
      return jb;
    }
    const int jb = argmin(top.cost1, index1, best_cost);
    if (jb < 0) return -1;
    // In each lane the best unless it is excluded (a lane holds at most one of the three),
    // then the lane's second.
    const V distance = cv::v_absdiff(index1, Ops::all(jb));
    const V excluded = cv::v_min(distance, Ops::all(1)) == distance;  // distance <= 1
    const V cost2 = cv::v_select(excluded, top.cost2, top.cost1);
    const V index2 = cv::v_select(excluded, Ops::add(top.start2, iota), index1);
    *j2 = argmin(cost2, index2, second_cost);
    return jb;
  }
};

// Right-view votes of one cost vector at cells `right_cost` / `right_index` (one per lane): a
// strictly lower cost takes the cell, so ties keep the earlier vote, the smaller disparity
// (callers visit the left columns in ascending order).
template <typename V>
EMBEDDED_STEREO_INLINE void voteRightView(const V& cost, const V& lane, typename LaneOps<V>::Lane* right_cost,
                                          typename LaneOps<V>::Lane* right_index) {
  const V held = cv::vx_load(right_cost);
  const V lower = cv::v_min(cost, held);
  cv::v_store(right_cost, lower);
  cv::v_store(right_index, cv::v_select(lower == held, cv::vx_load(right_index), lane));
}

// Right-view disparities of one row from its votes (cell x_r of each array at [x_r]):
// d = max_disparity - lane, invalid where no candidate voted.
template <typename V>
void writeRightView(const typename LaneOps<V>::Lane* right_cost, const typename LaneOps<V>::Lane* right_index,
                    int width, int dmax, int16_t* out) {
  using Ops = LaneOps<V>;
  using Lane = typename Ops::Lane;
  int xr = 0;
  if constexpr (sizeof(Lane) == sizeof(int16_t)) {
    // int16 wraps like uint16.
    const V vd = Ops::all(dmax), vmax = Ops::all(Ops::kMax);
    const V invalid = Ops::all(static_cast<uint16_t>(kInvalidDisparity16));
    for (; xr + V::nlanes <= width; xr += V::nlanes) {
      const V c = cv::vx_load(right_cost + xr);
      const V d = Ops::sub(vd, cv::vx_load(right_index + xr));
      cv::v_store(reinterpret_cast<Lane*>(out + xr), cv::v_select(c == vmax, invalid, d));
    }
  }
  for (; xr < width; ++xr) {
    out[xr] = right_cost[xr] == Ops::kMax ? kInvalidDisparity16
                                          : static_cast<int16_t>(dmax - static_cast<int>(right_index[xr]));
  }
}

template <typename V>
struct StripeMatcher {
  using Ops = LaneOps<V>;
  using Lane = typename Ops::Lane;
  using Pixel = typename Ops::Pixel;
  using PixelVec = typename Ops::PixelVec;
  static constexpr int L = V::nlanes;  // cost lanes; a block of 2L lanes is one pixel vector

  const KernelArgs& a;
  Lane* column_sums;
  Lane* window_sums;
  Lane* small_column_sums;  // the window 2 smaller, when a.small_window
  Lane* small_window_sums;
  Lane* right_cost;
  Lane* right_index;
  int W, r, D, Dp, dmax, right_length;
  LaneSearch<V> search;

  StripeMatcher(const KernelArgs& args, const StripeBuffers& b)
      : a(args),
        column_sums(static_cast<Lane*>(b.column_sums) + args.padded_range),  // after column -1
        window_sums(static_cast<Lane*>(b.window_sums)),
        small_column_sums(static_cast<Lane*>(b.small_column_sums) + args.padded_range),
        small_window_sums(static_cast<Lane*>(b.small_window_sums)),
        right_cost(static_cast<Lane*>(b.right_cost)),
        right_index(static_cast<Lane*>(b.right_index)),
        W(args.width),
        r(args.radius),
        D(args.range),
        Dp(args.padded_range),
        dmax(args.min_disparity + args.range - 1),
        right_length(b.right_length) {}

  // Right-image row such that row[x + j] is R(x - d) for lane j.
  const Pixel* rightRow(int y) const {
    return a.right_padded->ptr<Pixel>(y) + a.right_pad - dmax;
  }

  // Lanes j, j+L of |L(x) - R(x - d)| for one row (l: L(x) in every lane).
  static void absDiff(const PixelVec& l, const Pixel* right, V* lo, V* hi) {
    cv::v_expand(cv::v_absdiff(l, cv::vx_load(right)), *lo, *hi);
  }

  // sums = sum of |L - R| over rows y_first .. y_last, for every column (and column -1 = 0).
  void initColumns(Lane* sums, int y_first, int y_last) {
    std::fill(sums - Dp, sums + static_cast<size_t>(W) * Dp, Lane(0));
    for (int y = y_first; y <= y_last; ++y) {
      const Pixel* l = a.left->ptr<Pixel>(y);
      const Pixel* rr = rightRow(y);
      for (int x = 0; x < W; ++x) {
        Lane* cs = sums + static_cast<size_t>(x) * Dp;
        const PixelVec lx = Ops::allPixels(l[x]);
        for (int j = 0; j < Dp; j += 2 * L) {
          V lo, hi;
          absDiff(lx, rr + x + j, &lo, &hi);
          cv::v_store(cs + j, Ops::add(cv::vx_load(cs + j), lo));
          cv::v_store(cs + j + L, Ops::add(cv::vx_load(cs + j + L), hi));
        }
      }
    }
  }

  // Rows entering (y + r) and leaving (y - r - 1) the window of centre row y.
  struct RowPair {
    const Pixel *left_in, *left_out, *right_in, *right_out;
  };

  // The left pixels of column x entering and leaving the window, in every lane.
  struct ColumnPixels {
    PixelVec in, out;
  };
  static ColumnPixels columnPixels(const RowPair& rows, int x) {
    return {Ops::allPixels(rows.left_in[x]), Ops::allPixels(rows.left_out[x])};
  }

  // Moves lanes j .. j + 2L of column x of column_sums down one row.
  static void slideColumn(const ColumnPixels& p, RowPair rows, int x, int j, Lane* cs, V* c0, V* c1) {
    V i0, i1, o0, o1;
    absDiff(p.in, rows.right_in + x + j, &i0, &i1);
    absDiff(p.out, rows.right_out + x + j, &o0, &o1);
    *c0 = Ops::sub(Ops::add(cv::vx_load(cs + j), i0), o0);
    *c1 = Ops::sub(Ops::add(cv::vx_load(cs + j + L), i1), o1);
    cv::v_store(cs + j, *c0);
    cv::v_store(cs + j + L, *c1);
  }

  static Cost toCost(Lane c) { return c == Ops::kMax ? kMaxCost : static_cast<Cost>(c); }

  // Output rows of one centre row.
  struct RowOutput {
    int16_t* disparity;
    int16_t* best;
    int32_t* cost;
    int16_t* second;
    int32_t* second_cost;
    int16_t* right;
    int16_t* small;  // small-window disparity, or null
  };

  // Centre pixel x of the current row: moves the window sums one column right (column x + r
  // in, slid down a row first when kSlide; column x - r - 1 out), tracks the best two costs and
  // votes for the right view. kMasked: some lanes (border truncation, padding) are not searched.
  // kBlocks: padded_range / (2L) when known at compile time (the block loop is then unrolled
  // and its lane indices are constants), 0 otherwise.
  template <bool kSlide, bool kMasked, bool kSmall, int kBlocks>
  // (Members and rows are copied into locals: stores through the lane pointers could alias
  // them, and the compiler would reload them after every store.)
  EMBEDDED_STEREO_INLINE void matchPixel(int x, const RowPair rows, const RowPair small_rows,
                                         const RowOutput& out) {
    Lane* const window_sums = this->window_sums;
    Lane* const small_window_sums = this->small_window_sums;
    const int r = this->r, Dp = this->Dp, dmax = this->dmax, W = this->W, D = this->D;
    const V iota = search.iota;
    const int jlo = std::max(0, dmax - (x - r));
    const int jhi = std::min(D - 1, dmax - (x - (W - 1 - r)));
    const V vmax = Ops::all(Ops::kMax);
    // No lane fits (jhi < jlo): mask all of them.
    const V vlo = Ops::all(jhi < jlo ? Dp : jlo), vhi = Ops::all(std::max(jhi, 0));
    Lane* const column_sums = this->column_sums;
    Lane* const small_column_sums = this->small_column_sums;
    Lane* cs_in = column_sums + static_cast<size_t>(x + r) * Dp;
    const Lane* cs_out = column_sums + (static_cast<ptrdiff_t>(x) - r - 1) * Dp;  // -1: zeros
    // The small window (radius r - 1) moves by column x + r - 1 in and column x - r out.
    Lane* small_in = small_column_sums + static_cast<size_t>(x + r - 1) * Dp;
    const Lane* small_out = small_column_sums + static_cast<size_t>(x - r) * Dp;
    Lane* rc = right_cost + (x - dmax + a.right_offset);
    Lane* ri = right_index + (x - dmax + a.right_offset);
    const Subpixel subpixel = a.subpixel;
    const V step = Ops::all(L);
    V start = Ops::all(0);
    TopTwo<V> top{vmax, start, vmax, start};
    V small_cost = vmax, small_start = start;
    ColumnPixels pixels{}, small_pixels{};
    if (kSlide) pixels = columnPixels(rows, x + r);
    if (kSlide && kSmall) small_pixels = columnPixels(small_rows, x + r - 1);
    const int blocks = kBlocks > 0 ? kBlocks : Dp / (2 * L);
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC unroll 4
#endif
    for (int b = 0; b < blocks; ++b) {
      const int j = b * 2 * L;
      V c[2], sc[2];
      if (kSlide) {
        slideColumn(pixels, rows, x + r, j, cs_in, &c[0], &c[1]);
        if (kSmall) slideColumn(small_pixels, small_rows, x + r - 1, j, small_in, &sc[0], &sc[1]);
      } else {
        c[0] = cv::vx_load(cs_in + j);
        c[1] = cv::vx_load(cs_in + j + L);
        if (kSmall) {
          sc[0] = cv::vx_load(small_in + j);
          sc[1] = cv::vx_load(small_in + j + L);
        }
      }
      for (int h = 0; h < 2; ++h) {
        const int jj = j + h * L;
        V w = Ops::add(cv::vx_load(window_sums + jj), Ops::sub(c[h], cv::vx_load(cs_out + jj)));
        cv::v_store(window_sums + jj, w);
        const V lane = Ops::add(iota, start);
        V outside;
        if (kMasked) {
          outside = (lane < vlo) | (lane > vhi);
          w = cv::v_select(outside, vmax, w);
        }
        top.add(w, start);
        if (kSmall) {
          V ws = Ops::add(cv::vx_load(small_window_sums + jj), Ops::sub(sc[h], cv::vx_load(small_out + jj)));
          cv::v_store(small_window_sums + jj, ws);
          if (kMasked) ws = cv::v_select(outside, vmax, ws);  // same candidates as the main window
          const V lower = cv::v_min(small_cost, ws);
          small_start = cv::v_select(lower == ws, start, small_start);  // ties: higher lane
          small_cost = lower;
        }
        voteRightView(w, lane, rc + jj, ri + jj);
        start = Ops::add(start, step);
      }
    }
    Lane best_cost, second_cost;
    int j2;
    const int jb = search.bestTwo(top, &best_cost, &j2, &second_cost);
    if (jb < 0) {
      writeInvalid(out, x);
      return;
    }
    if (kSmall) {
      Lane small_min;
      out.small[x] = static_cast<int16_t>(dmax - search.argmin(small_cost, Ops::add(small_start, iota), &small_min));
    }
    const int d = dmax - jb;
    out.best[x] = static_cast<int16_t>(d);
    out.cost[x] = static_cast<Cost>(best_cost);
    out.second[x] = j2 < 0 ? kInvalidDisparity16 : static_cast<int16_t>(dmax - j2);
    out.second_cost[x] = j2 < 0 ? kMaxCost : static_cast<Cost>(second_cost);
    // Neighbour costs d - 1 (lane jb + 1) and d + 1 (lane jb - 1), if searched here.
    const Cost c_minus = jb + 1 <= jhi ? toCost(window_sums[jb + 1]) : kMaxCost;
    const Cost c_plus = jb - 1 >= jlo ? toCost(window_sums[jb - 1]) : kMaxCost;
    out.disparity[x] = refineSubpixel(d, c_minus, static_cast<Cost>(best_cost), c_plus, subpixel);
  }

  // Each variant is its own function (not inlined into matchRow), so the register allocation of
  // one variant's loop does not pay for the others'. Centre columns [x0, x1).
  template <bool kSlide, bool kMasked, bool kSmall, int kBlocks>
  EMBEDDED_STEREO_NOINLINE void matchSpan(int x0, int x1, const RowPair& rows, const RowPair& small_rows,
                                          const RowOutput& out) {
    for (int x = x0; x < x1; ++x) matchPixel<kSlide, kMasked, kSmall, kBlocks>(x, rows, small_rows, out);
  }

  // Interior columns need no lane masking (every searched disparity fits); they get a loop
  // unrolled for the common block counts.
  template <bool kSlide, bool kSmall>
  void matchColumns(const RowPair& rows, const RowPair& small_rows, const RowOutput& out) {
    const int x_end = W - r;
    int x0 = x_end, x1 = x_end;  // interior [x0, x1)
    if (D == Dp) {
      x0 = std::min(x_end, std::max(r, dmax + r));                           // jlo == 0
      x1 = std::max(x0, std::min(x_end, W - r + (dmax - (D - 1))));          // jhi == D - 1
    }
    matchSpan<kSlide, true, kSmall, 0>(r, x0, rows, small_rows, out);
    switch (Dp / (2 * L)) {
      case 1: matchSpan<kSlide, false, kSmall, 1>(x0, x1, rows, small_rows, out); break;
      case 2: matchSpan<kSlide, false, kSmall, 2>(x0, x1, rows, small_rows, out); break;
      case 4: matchSpan<kSlide, false, kSmall, 4>(x0, x1, rows, small_rows, out); break;
      default: matchSpan<kSlide, false, kSmall, 0>(x0, x1, rows, small_rows, out); break;
    }
    matchSpan<kSlide, true, kSmall, 0>(x1, x_end, rows, small_rows, out);
  }

  // window = sum of columns 0 .. columns - 1 of sums (slid down a row first if `slide`).
  void startWindow(Lane* sums, Lane* window, int columns, bool slide, const RowPair& rows) {
    for (int j = 0; j < Dp; j += 2 * L) {
      V w0 = Ops::all(0), w1 = Ops::all(0);
      for (int x = 0; x < columns; ++x) {
        Lane* cs = sums + static_cast<size_t>(x) * Dp;
        V c0, c1;
        if (slide) {
          slideColumn(columnPixels(rows, x), rows, x, j, cs, &c0, &c1);
        } else {
          c0 = cv::vx_load(cs + j);
          c1 = cv::vx_load(cs + j + L);
        }
        w0 = Ops::add(w0, c0);
        w1 = Ops::add(w1, c1);
      }
      cv::v_store(window + j, w0);
      cv::v_store(window + j + L, w1);
    }
  }

  // One centre row. `slide`: move column_sums from row y - 1 first (false on a stripe's first row).
  void matchRow(int y, bool slide) {
    MatchingEvidence& e = *a.out;
    const RowOutput out{e.disparity.ptr<int16_t>(y), e.best_disparity.ptr<int16_t>(y),
                        e.best_cost.ptr<int32_t>(y), e.second_disparity.ptr<int16_t>(y),
                        e.second_cost.ptr<int32_t>(y), e.right_disparity.ptr<int16_t>(y),
                        a.small_window ? e.small_window_disparity.ptr<int16_t>(y) : nullptr};
    RowPair rows{}, small_rows{};
    if (slide) {
      rows = {a.left->ptr<Pixel>(y + r), a.left->ptr<Pixel>(y - r - 1), rightRow(y + r), rightRow(y - r - 1)};
      small_rows = {a.left->ptr<Pixel>(y + r - 1), a.left->ptr<Pixel>(y - r), rightRow(y + r - 1), rightRow(y - r)};
    }
    const V vmax = Ops::all(Ops::kMax);
    for (int i = 0; i + L <= right_length; i += L) cv::v_store(right_cost + i, vmax);

    // Window sums of the virtual centre column r - 1, before the first step: the main window
    // covers columns -1 (zeros) .. 2r - 1, the small one 0 .. 2r - 2.
    startWindow(column_sums, window_sums, 2 * r, slide, rows);
    if (a.small_window) startWindow(small_column_sums, small_window_sums, 2 * r - 1, slide, small_rows);
    for (int x = 0; x < r; ++x) writeInvalid(out, x);
    for (int x = W - r; x < W; ++x) writeInvalid(out, x);
    if (slide) {
      if (a.small_window) {
        matchColumns<true, true>(rows, small_rows, out);
      } else {
        matchColumns<true, false>(rows, small_rows, out);
      }
    } else if (a.small_window) {
      matchColumns<false, true>(rows, small_rows, out);
    } else {
      matchColumns<false, false>(rows, small_rows, out);
    }

    writeRightView<V>(right_cost + a.right_offset, right_index + a.right_offset, W, dmax, out.right);
  }

  static void writeInvalid(const RowOutput& out, int x) {
    if (out.small) out.small[x] = kInvalidDisparity16;
    out.disparity[x] = kInvalidDisparity16;
    out.best[x] = kInvalidDisparity16;
    out.cost[x] = kMaxCost;
    out.second[x] = kInvalidDisparity16;
    out.second_cost[x] = kMaxCost;
  }

  void run() {
    initColumns(column_sums, a.y_begin - r, a.y_begin + r);
    if (a.small_window) initColumns(small_column_sums, a.y_begin - r + 1, a.y_begin + r - 1);
    for (int y = a.y_begin; y < a.y_end; ++y) matchRow(y, y > a.y_begin);
  }
};

template <typename V>
void matchStripe(const KernelArgs& args, const StripeBuffers& buffers) {
  StripeMatcher<V> m(args, buffers);
  m.run();
}
