// Cost-volume kernels written once with OpenCV universal intrinsics; included by each
// cost_volume_kernel_<isa>.cpp inside its own namespace after sad_kernel_impl.h (LaneOps,
// TopTwo, LaneSearch).
//
// Lane order as in the SAD kernel: lane j of a cost vector holds disparity d = max_disparity - j,
// so the right-image pixels (and census codes) of consecutive lanes are consecutive in memory,
// and so are the right-view cells they vote for.
//
// A pass runs over centre rows in its scan order. For each row:
//  1. the pixel costs of the row entering the window (census Hamming distance, |L - R| of the
//     prefiltered images, or both) replace those of the row leaving it, and the column sums
//     follow (running sums, thesis eq. 5.2; uint16 arithmetic wraps, every true sum fits);
//  2. window sums along the row give each centre pixel's cost; disparities not searched there
//     get the frame's invalid cost, padding lanes 0xFFFF;
//  3. the pass's semi-global paths (Hirschmueller 2008, eq. 13):
//       L(p, d) = C(p, d) + min(L(q, d), L(q, d - 1) + P1, L(q, d + 1) + P1, min_k L(q, k) + P2)
//                 - min_k L(q, k)
//     with q the predecessor of p on the path (a path starts where q is not a candidate pixel:
//     its costs read as 0, so L = C); their sum, saturating at 0xFFFF (options validation keeps
//     every searched sum below it);
//  4. the row's sums are stored, or go to winner-take-all: best and second best (outside best
//     +-1), subpixel from the neighbours, the right-view minimum.
//
// (No include guard: included once per instruction set.)

using CostVector = cv::v_uint16;
constexpr int kCostLanes = CostVector::nlanes;
using Byte = cv::v_uint8;  // one pixel vector: 2 * kCostLanes lanes

EMBEDDED_STEREO_INLINE CostVector allCost(int v) { return cv::vx_setall_u16(static_cast<uint16_t>(v)); }

// Census byte planes of rows [0, H) (see CostVolumeKernels::census).
void censusTransform(const cv::Mat& grey, int cw, int ch, int pad, int cols, std::vector<cv::Mat>* planes) {
  const int W = grey.cols, H = grey.rows, rx = cw / 2, ry = ch / 2;
  const int bits = cw * ch - 1, bytes = (bits + 7) / 8;
  planes->resize(bytes);
  // The codes of [rx, W - rx) x [ry, H - ry) are written below, every frame; the border and
  // the padding only at allocation (zeros): no searched disparity reads them.
  for (cv::Mat& p : *planes) {
    if (p.rows == H && p.cols == cols && p.type() == CV_8UC1) continue;
    p.create(H, cols, CV_8UC1);
    p.setTo(0);
  }
  // Offsets of the window in raster order, centre skipped.
  int offsets[2][64];
  int n = 0;
  for (int dy = -ry; dy <= ry; ++dy) {
    for (int dx = -rx; dx <= rx; ++dx) {
      if (dy == 0 && dx == 0) continue;
      offsets[0][n] = dy, offsets[1][n] = dx;
      ++n;
    }
  }
  const int x0 = rx, x1 = W - rx;  // [x0, x1)
  const uint8_t* neighbour[64];
  for (int y = ry; y < H - ry; ++y) {
    const uint8_t* centre = grey.ptr<uint8_t>(y);
    for (int k = 0; k < bits; ++k) neighbour[k] = grey.ptr<uint8_t>(y + offsets[0][k]) + offsets[1][k];
    for (int b = 0; b < bytes; ++b) {
      uint8_t* out = (*planes)[b].ptr<uint8_t>(y) + pad;
      const int k0 = 8 * b, n = std::min(bits, k0 + 8) - k0;
      const uint8_t* const* src = neighbour + k0;
      int x = x0;
      for (; x + Byte::nlanes <= x1; x += Byte::nlanes) {
        const Byte c = cv::vx_load(centre + x);
        Byte code = cv::vx_setall_u8(0), bit = cv::vx_setall_u8(1);
        for (int k = 0; k < n; ++k) {
          code = code | ((cv::vx_load(src[k] + x) < c) & bit);
          bit = cv::v_add_wrap(bit, bit);
        }
        cv::v_store(out + x, code);
      }
      for (; x < x1; ++x) {
        unsigned code = 0;
        for (int k = 0; k < n; ++k) code |= (src[k][x] < centre[x] ? 1u : 0u) << k;
        out[x] = static_cast<uint8_t>(code);
      }
    }
  }
}

template <unsigned kPaths>
struct CostVolumeRunner {
  const CostVolumeFrame& f;
  const CostVolumeBuffers& b;
  LaneSearch<CostVector> search;
  int W, H, r, mx, my, D, Dp, dmax, cx0;
  int fixed_p2;  // P2 when it does not depend on the gradient, else -1

  CostVolumeRunner(const CostVolumeFrame& frame, const CostVolumeBuffers& buffers)
      : f(frame),
        b(buffers),
        W(frame.width),
        H(frame.height),
        r(frame.radius),
        mx(frame.margin_x),
        my(frame.margin_y),
        D(frame.range),
        Dp(frame.padded_range),
        dmax(frame.min_disparity + frame.range - 1),
        cx0(frame.margin_x - frame.radius),
        fixed_p2(frame.p2_of_gradient[0] == frame.p2_of_gradient[255] ? frame.p2_of_gradient[0] : -1) {}

  uint16_t* pixelRow(int y) const {
    const int rows = 2 * r + 1;
    return b.pixel_rows + static_cast<size_t>(((y % rows) + rows) % rows) * W * Dp;
  }

  // Pixel costs of image row y, columns [cx0, W - cx0), every lane.
  void computePixelRow(int y, uint16_t* out) const {
    const int right_base = f.right_pad - dmax;
    const uint8_t* lf = f.left_filtered ? f.left_filtered->ptr<uint8_t>(y) : nullptr;
    const uint8_t* rf = f.left_filtered ? f.right_padded->ptr<uint8_t>(y) + right_base : nullptr;
    const int bytes = f.left_census ? static_cast<int>(f.left_census->size()) : 0;
    const uint8_t* lc[8] = {};
    const uint8_t* rc[8] = {};
    for (int k = 0; k < bytes; ++k) {
      lc[k] = (*f.left_census)[k].ptr<uint8_t>(y);
      rc[k] = (*f.right_census)[k].ptr<uint8_t>(y) + right_base;
    }
    for (int x = cx0; x < W - cx0; ++x) {
      uint16_t* o = out + static_cast<size_t>(x) * Dp;
      Byte lcode[8];
      for (int k = 0; k < bytes; ++k) lcode[k] = cv::vx_setall_u8(lc[k][x]);
      const Byte lpix = cv::vx_setall_u8(lf ? lf[x] : 0);
      for (int j = 0; j < Dp; j += 2 * kCostLanes) {
        CostVector lo = allCost(0), hi = allCost(0);
        if (bytes > 0) {
          Byte h = cv::v_popcount(cv::vx_load(rc[0] + x + j) ^ lcode[0]);
          for (int k = 1; k < bytes; ++k) h = h + cv::v_popcount(cv::vx_load(rc[k] + x + j) ^ lcode[k]);
          cv::v_expand(h, lo, hi);
        }
        if (lf) {
          CostVector slo, shi;
          cv::v_expand(cv::v_absdiff(lpix, cv::vx_load(rf + x + j)), slo, shi);
          lo = cv::v_add_wrap(lo, slo);
          hi = cv::v_add_wrap(hi, shi);
        }
        cv::v_store(o + j, lo);
        cv::v_store(o + j + kCostLanes, hi);
      }
    }
  }

  // Column sums of the window of centre row y from scratch (pixel rows y - r .. y + r).
  void startColumns(int y) {
    const size_t n = static_cast<size_t>(W) * Dp;
    std::fill(b.column_sums, b.column_sums + n, uint16_t(0));
    for (int yy = y - r; yy <= y + r; ++yy) {
      uint16_t* row = pixelRow(yy);
      computePixelRow(yy, row);
      for (size_t i = static_cast<size_t>(cx0) * Dp; i < static_cast<size_t>(W - cx0) * Dp; i += kCostLanes) {
        cv::v_store(b.column_sums + i, cv::v_add_wrap(cv::vx_load(b.column_sums + i), cv::vx_load(row + i)));
      }
    }
  }

  // Moves the column sums from centre row y - sy to y.
  void slideColumns(int y, int sy) {
    const int leaving = y - sy * (r + 1), entering = y + sy * r;
    uint16_t* row = pixelRow(leaving);  // the same slot as `entering`
    const size_t i0 = static_cast<size_t>(cx0) * Dp, i1 = static_cast<size_t>(W - cx0) * Dp;
    for (size_t i = i0; i < i1; i += kCostLanes) {
      cv::v_store(b.column_sums + i, cv::v_sub_wrap(cv::vx_load(b.column_sums + i), cv::vx_load(row + i)));
    }
    computePixelRow(entering, row);
    for (size_t i = i0; i < i1; i += kCostLanes) {
      cv::v_store(b.column_sums + i, cv::v_add_wrap(cv::vx_load(b.column_sums + i), cv::vx_load(row + i)));
    }
  }

  // Searched lanes of centre column x: [jlo, jhi] (empty when jhi < jlo).
  void searched(int x, int* jlo, int* jhi) const {
    *jlo = std::max(0, dmax - (x - mx));
    *jhi = std::min(D - 1, dmax - (x - (W - 1 - mx)));
  }

  // cost_row = window sums of centre row y (column sums already at y), masked.
  void computeCostRow(int y) {
    uint16_t* cost = b.cost_row;
    if (r == 0) {
      computePixelRow(y, cost);  // the window is the pixel (cx0 == mx)
    } else {
      // Window of centre mx: columns mx - r .. mx + r.
      for (int j = 0; j < Dp; j += kCostLanes) {
        CostVector w = allCost(0);
        for (int x = mx - r; x <= mx + r; ++x) {
          w = cv::v_add_wrap(w, cv::vx_load(b.column_sums + static_cast<size_t>(x) * Dp + j));
        }
        cv::v_store(cost + static_cast<size_t>(mx) * Dp + j, w);
      }
      for (int x = mx + 1; x < W - mx; ++x) {
        const uint16_t* in = b.column_sums + static_cast<size_t>(x + r) * Dp;
        const uint16_t* out = b.column_sums + static_cast<size_t>(x - r - 1) * Dp;
        const uint16_t* prev = cost + static_cast<size_t>(x - 1) * Dp;
        uint16_t* c = cost + static_cast<size_t>(x) * Dp;
        for (int j = 0; j < Dp; j += kCostLanes) {
          cv::v_store(c + j, cv::v_sub_wrap(cv::v_add_wrap(cv::vx_load(prev + j), cv::vx_load(in + j)),
                                            cv::vx_load(out + j)));
        }
      }
    }
    // Disparities not searched at a column: the invalid cost; padding lanes: 0xFFFF.
    const CostVector invalid = allCost(f.invalid_cost), full = allCost(0xFFFF), last = allCost(D - 1);
    for (int x = mx; x < W - mx; ++x) {
      int jlo, jhi;
      searched(x, &jlo, &jhi);
      if (jlo == 0 && jhi == D - 1 && D == Dp) continue;
      const CostVector vlo = allCost(jhi < jlo ? Dp : jlo), vhi = allCost(std::max(jhi, 0));
      uint16_t* c = cost + static_cast<size_t>(x) * Dp;
      for (int j = 0; j < Dp; j += kCostLanes) {
        const CostVector lane = cv::v_add_wrap(search.iota, allCost(j));
        CostVector v = cv::v_select((lane < vlo) | (lane > vhi), invalid, cv::vx_load(c + j));
        cv::v_store(c + j, cv::v_select(lane > last, full, v));
      }
    }
  }

  // One path step over every lane: out = C + min(prev, prev -+ 1 + P1, min + P2) - min.
  EMBEDDED_STEREO_INLINE static CostVector step(const CostVector& c, const uint16_t* prev, const CostVector& p1,
                                                const CostVector& min_prev, const CostVector& min_prev_p2) {
    const CostVector a = cv::vx_load(prev);
    const CostVector n = cv::v_min(cv::vx_load(prev - 1), cv::vx_load(prev + 1)) + p1;  // saturating
    const CostVector t = cv::v_min(cv::v_min(a, n), min_prev_p2);
    return c + cv::v_sub_wrap(t, min_prev);  // saturating: only padding lanes reach 0xFFFF
  }

  int p2(int x, int y, int px, int py) const {
    if (fixed_p2 >= 0) return fixed_p2;
    const int g = std::abs(static_cast<int>(f.grey->ptr<uint8_t>(y)[x]) -
                           static_cast<int>(f.grey->ptr<uint8_t>(py)[px]));
    return f.p2_of_gradient[g];
  }

  bool candidate(int x, int y) const { return x >= mx && x < W - mx && y >= my && y < H - my; }

  // The semi-global paths of centre row y into sum_row (plus `add`, a stored row, if kAdd).
  template <bool kAdd>
  void aggregateRow(int y, const CostVolumePass& pass, int parity, const uint16_t* add) {
    const int sx = pass.sx, sy = pass.sy, stride = b.path_stride, off = b.path_offset;
    uint16_t* const* prev_rows = b.path_rows[parity];
    uint16_t* const* cur_rows = b.path_rows[parity ^ 1];
    uint16_t* const* prev_mins = b.path_mins[parity];
    uint16_t* const* cur_mins = b.path_mins[parity ^ 1];
    const CostVector p1 = allCost(f.p1);
    // The along-row path starts from zeros.
    std::fill(b.along_row[0] + off, b.along_row[0] + off + Dp, uint16_t(0));
    uint16_t* along_prev = b.along_row[0] + off;
    uint16_t* along_next = b.along_row[1] + off;
    uint16_t along_min = 0;
    const int x_begin = sx > 0 ? mx : W - 1 - mx, x_end = sx > 0 ? W - mx : mx - 1;
    const int py = y - sy;
    const bool row_above = candidate(mx, py);
    // Previous-row costs of the three row paths, column x at x + 1.
    const uint16_t* prev_v = prev_rows[0] + off + stride;
    const uint16_t* prev_a = prev_rows[1] + off + stride;
    const uint16_t* prev_b = prev_rows[2] + off + stride;
    uint16_t* cur_v = cur_rows[0] + off + stride;
    uint16_t* cur_a = cur_rows[1] + off + stride;
    uint16_t* cur_b = cur_rows[2] + off + stride;
    const uint16_t* min_v = prev_mins[0] + 1;
    const uint16_t* min_a = prev_mins[1] + 1;
    const uint16_t* min_b = prev_mins[2] + 1;
    uint16_t* next_min_v = cur_mins[0] + 1;
    uint16_t* next_min_a = cur_mins[1] + 1;
    uint16_t* next_min_b = cur_mins[2] + 1;
    for (int x = x_begin; x != x_end; x += sx) {
      const uint16_t* c = b.cost_row + static_cast<size_t>(x) * Dp;
      uint16_t* s = b.sum_row + static_cast<size_t>(x) * Dp;
      const uint16_t* pv = prev_v + static_cast<ptrdiff_t>(x) * stride;
      const uint16_t* pa = prev_a + static_cast<ptrdiff_t>(x - sx) * stride;
      const uint16_t* pb = prev_b + static_cast<ptrdiff_t>(x + sx) * stride;
      uint16_t* ov = cur_v + static_cast<ptrdiff_t>(x) * stride;
      uint16_t* oa = cur_a + static_cast<ptrdiff_t>(x) * stride;
      uint16_t* ob = cur_b + static_cast<ptrdiff_t>(x) * stride;
      // Minimum of each predecessor and that plus its P2 (0 where the path starts: no P2 read).
      const int mh = along_min, mv = min_v[x], ma = min_a[x - sx], mb = min_b[x + sx];
      const int ph = candidate(x - sx, y) ? p2(x, y, x - sx, y) : 0;
      const int pvp = row_above ? p2(x, y, x, py) : 0;
      const int pap = row_above && candidate(x - sx, py) ? p2(x, y, x - sx, py) : 0;
      const int pbp = row_above && candidate(x + sx, py) ? p2(x, y, x + sx, py) : 0;
      const CostVector vh = allCost(mh), vh2 = allCost(std::min(0xFFFF, mh + ph));
      const CostVector vv = allCost(mv), vv2 = allCost(std::min(0xFFFF, mv + pvp));
      const CostVector va = allCost(ma), va2 = allCost(std::min(0xFFFF, ma + pap));
      const CostVector vb = allCost(mb), vb2 = allCost(std::min(0xFFFF, mb + pbp));
      CostVector acc_h = allCost(0xFFFF), acc_v = acc_h, acc_a = acc_h, acc_b = acc_h;
      for (int j = 0; j < Dp; j += kCostLanes) {
        const CostVector cj = cv::vx_load(c + j);
        CostVector sum = kAdd ? cv::vx_load(add + static_cast<size_t>(x) * Dp + j) : allCost(0);
        // One path's step: its costs at p, their minimum so far, their share of the sum.
        auto path = [&](const uint16_t* prev, uint16_t* out, const CostVector& m, const CostVector& m2,
                        CostVector* acc) {
          const CostVector l = step(cj, prev + j, p1, m, m2);
          cv::v_store(out + j, l);
          *acc = cv::v_min(*acc, l);
          sum = sum + l;
        };
        if (kPaths & kPathAlongRow) path(along_prev, along_next, vh, vh2, &acc_h);
        if (kPaths & kPathAcrossRows) path(pv, ov, vv, vv2, &acc_v);
        if (kPaths & kPathDiagonalA) path(pa, oa, va, va2, &acc_a);
        if (kPaths & kPathDiagonalB) path(pb, ob, vb, vb2, &acc_b);
        cv::v_store(s + j, sum);
      }
      if (kPaths & kPathAlongRow) {
        along_min = LaneOps<CostVector>::reduceMin(acc_h);
        std::swap(along_prev, along_next);
      }
      if (kPaths & kPathAcrossRows) next_min_v[x] = LaneOps<CostVector>::reduceMin(acc_v);
      if (kPaths & kPathDiagonalA) next_min_a[x] = LaneOps<CostVector>::reduceMin(acc_a);
      if (kPaths & kPathDiagonalB) next_min_b[x] = LaneOps<CostVector>::reduceMin(acc_b);
    }
  }

  static Cost toCost(uint16_t c) { return c == 0xFFFF ? kMaxCost : static_cast<Cost>(c); }

  // Output rows of one centre row.
  struct RowOutput {
    int16_t *disparity, *best, *second, *right;
    int32_t *best_cost, *second_cost;
  };

  static void writeInvalid(const RowOutput& out, int x) {
    out.disparity[x] = out.best[x] = out.second[x] = kInvalidDisparity16;
    out.best_cost[x] = out.second_cost[x] = kMaxCost;
  }

  // Winner-take-all of centre pixel x. kMasked: some lanes (border truncation, padding) are not
  // searched. kBlocks: padded_range / kCostLanes when known at compile time (the lane loop is
  // then unrolled), 0 otherwise.
  template <bool kMasked, int kBlocks>
  EMBEDDED_STEREO_INLINE void decidePixel(int x, const uint16_t* sums, const RowOutput& out) const {
    int jlo, jhi;
    searched(x, &jlo, &jhi);
    const uint16_t* s = sums + static_cast<size_t>(x) * Dp;
    const CostVector full = allCost(0xFFFF), step = allCost(kCostLanes), iota = search.iota;
    const CostVector vlo = allCost(jhi < jlo ? Dp : jlo), vhi = allCost(std::max(jhi, 0));
    uint16_t* rcx = b.right_cost + (x - dmax + f.right_offset);
    uint16_t* rix = b.right_index + (x - dmax + f.right_offset);
    CostVector start = allCost(0);
    TopTwo<CostVector> top{full, start, full, start};
    const int blocks = kBlocks > 0 ? kBlocks : Dp / kCostLanes;
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC unroll 8
#endif
    for (int k = 0; k < blocks; ++k) {
      const int j = k * kCostLanes;
      const CostVector lane = cv::v_add_wrap(iota, start);
      CostVector w = cv::vx_load(s + j);
      if (kMasked) w = cv::v_select((lane < vlo) | (lane > vhi), full, w);
      top.add(w, start);
      voteRightView(w, lane, rcx + j, rix + j);
      start = cv::v_add_wrap(start, step);
    }
    uint16_t c1, c2;
    int j2;
    const int jb = search.bestTwo(top, &c1, &j2, &c2);
    if (jb < 0) {
      writeInvalid(out, x);
      return;
    }
    const int d = dmax - jb;
    out.best[x] = static_cast<int16_t>(d);
    out.best_cost[x] = static_cast<Cost>(c1);
    out.second[x] = j2 < 0 ? kInvalidDisparity16 : static_cast<int16_t>(dmax - j2);
    out.second_cost[x] = j2 < 0 ? kMaxCost : static_cast<Cost>(c2);
    const Cost c_minus = jb + 1 <= jhi ? toCost(s[jb + 1]) : kMaxCost;
    const Cost c_plus = jb - 1 >= jlo ? toCost(s[jb - 1]) : kMaxCost;
    out.disparity[x] = refineSubpixel(d, c_minus, static_cast<Cost>(c1), c_plus, f.subpixel);
  }

  // Each variant its own function, as in the SAD kernel. Centre columns [x0, x1).
  template <bool kMasked, int kBlocks>
  EMBEDDED_STEREO_NOINLINE void decideSpan(int x0, int x1, const uint16_t* sums, const RowOutput& out) const {
    for (int x = x0; x < x1; ++x) decidePixel<kMasked, kBlocks>(x, sums, out);
  }

  // Winner-take-all of centre row y from `sums` (width * padded_range).
  void decideRow(int y, const uint16_t* sums) const {
    MatchingEvidence& e = *f.out;
    const RowOutput out{e.disparity.ptr<int16_t>(y), e.best_disparity.ptr<int16_t>(y),
                        e.second_disparity.ptr<int16_t>(y), e.right_disparity.ptr<int16_t>(y),
                        e.best_cost.ptr<int32_t>(y), e.second_cost.ptr<int32_t>(y)};
    uint16_t* rc = b.right_cost;
    uint16_t* ri = b.right_index;
    const CostVector full = allCost(0xFFFF);
    for (int i = 0; i + kCostLanes <= b.right_length; i += kCostLanes) cv::v_store(rc + i, full);
    for (int x = 0; x < std::min(mx, W); ++x) writeInvalid(out, x);
    for (int x = std::max(mx, W - mx); x < W; ++x) writeInvalid(out, x);
    // Interior [x0, x1): every lane searched (jlo == 0, jhi == D - 1, no padding).
    const int x_end = W - mx;
    int x0 = x_end, x1 = x_end;
    if (D == Dp) {
      x0 = std::min(x_end, std::max(mx, dmax + mx));
      x1 = std::max(x0, std::min(x_end, W - mx + (dmax - (D - 1))));
    }
    decideSpan<true, 0>(mx, x0, sums, out);
    switch (Dp / kCostLanes) {
      case 2: decideSpan<false, 2>(x0, x1, sums, out); break;
      case 4: decideSpan<false, 4>(x0, x1, sums, out); break;
      case 8: decideSpan<false, 8>(x0, x1, sums, out); break;
      default: decideSpan<false, 0>(x0, x1, sums, out); break;
    }
    decideSpan<true, 0>(x1, x_end, sums, out);
    writeRightView<CostVector>(rc + f.right_offset, ri + f.right_offset, W, dmax, out.right);
  }

  void run(const CostVolumePass& pass) {
    const int stride = b.path_stride;
    // Path buffers: zero costs (a path's start), 0xFFFF guard lanes.
    if (kPaths != 0) {
      for (int parity = 0; parity < 2; ++parity) {
        for (int k = 0; k < 3; ++k) {
          std::fill(b.path_rows[parity][k], b.path_rows[parity][k] + static_cast<size_t>(W + 2) * stride, uint16_t(0xFFFF));
          for (int x = 0; x < W + 2; ++x) {
            std::fill(b.path_rows[parity][k] + static_cast<size_t>(x) * stride + b.path_offset,
                      b.path_rows[parity][k] + static_cast<size_t>(x) * stride + b.path_offset + Dp, uint16_t(0));
          }
          std::fill(b.path_mins[parity][k], b.path_mins[parity][k] + W + 2, uint16_t(0));
        }
      }
      for (int i = 0; i < 2; ++i) std::fill(b.along_row[i], b.along_row[i] + stride, uint16_t(0xFFFF));
    }
    int parity = 0;
    const int sy = pass.sy;
    for (int y = pass.y_first;; y += sy) {
      if (r > 0) {
        if (y == pass.y_first) {
          startColumns(y);
        } else {
          slideColumns(y, sy);
        }
      }
      computeCostRow(y);
      const uint16_t* add = pass.output == PassOutput::kAddWta ? pass.add_volume + static_cast<size_t>(y) * W * Dp : nullptr;
      const uint16_t* sums = b.cost_row;
      if (kPaths != 0) {
        if (add) {
          aggregateRow<true>(y, pass, parity, add);
        } else {
          aggregateRow<false>(y, pass, parity, add);
        }
        parity ^= 1;
        sums = b.sum_row;
      }
      if (pass.output == PassOutput::kStore) {
        uint16_t* v = pass.volume + static_cast<size_t>(y) * W * Dp;
        std::copy(sums + static_cast<size_t>(mx) * Dp, sums + static_cast<size_t>(W - mx) * Dp, v + static_cast<size_t>(mx) * Dp);
      } else {
        decideRow(y, sums);
      }
      if (y == pass.y_last) break;
    }
  }
};

void runPass(const CostVolumeFrame& frame, const CostVolumePass& pass, const CostVolumeBuffers& buffers) {
  switch (pass.paths) {
    case 0: CostVolumeRunner<0>(frame, buffers).run(pass); break;
    case kPathAlongRow | kPathAcrossRows:
      CostVolumeRunner<kPathAlongRow | kPathAcrossRows>(frame, buffers).run(pass);
      break;
    case kPathDiagonalA | kPathDiagonalB:
      CostVolumeRunner<kPathDiagonalA | kPathDiagonalB>(frame, buffers).run(pass);
      break;
    default:
      CostVolumeRunner<kPathAlongRow | kPathAcrossRows | kPathDiagonalA | kPathDiagonalB>(frame, buffers).run(pass);
      break;
  }
}

void combineWta(const CostVolumeFrame& frame, const uint16_t* volume_a, const uint16_t* volume_b, int y0,
                int y1, const CostVolumeBuffers& buffers) {
  CostVolumeRunner<0> runner(frame, buffers);
  const size_t row = static_cast<size_t>(frame.width) * frame.padded_range;
  const size_t i0 = static_cast<size_t>(frame.margin_x) * frame.padded_range;
  const size_t i1 = static_cast<size_t>(frame.width - frame.margin_x) * frame.padded_range;
  for (int y = y0; y < y1; ++y) {
    const uint16_t* a = volume_a + y * row;
    const uint16_t* bb = volume_b + y * row;
    for (size_t i = i0; i < i1; i += kCostLanes) {
      cv::v_store(buffers.sum_row + i, cv::vx_load(a + i) + cv::vx_load(bb + i));
    }
    runner.decideRow(y, buffers.sum_row);
  }
}
