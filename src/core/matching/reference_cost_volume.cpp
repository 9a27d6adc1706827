// Brute-force reference of the matching rules in cost_volume_matcher.h: census codes bit by bit,
// every window summed directly, each semi-global path followed pixel by pixel over a full volume.
#include <algorithm>
#include <cstdint>
#include <vector>

#include "embedded_stereo/core/cost_volume_matcher.h"
#include "embedded_stereo/core/prefilter.h"
#include "embedded_stereo/core/sad_matcher.h"
#include "embedded_stereo/core/subpixel.h"

namespace embedded_stereo {
namespace {

int pixel(const cv::Mat& m, int y, int x) {
  return m.depth() == CV_8U ? m.ptr<uint8_t>(y)[x] : m.ptr<uint16_t>(y)[x];
}

// 8-bit grey level (16-bit shifted right by 8).
int pixel8(const cv::Mat& m, int y, int x) {
  return m.depth() == CV_8U ? m.ptr<uint8_t>(y)[x] : (m.ptr<uint16_t>(y)[x] >> 8);
}

int popcount64(uint64_t v) {
  int n = 0;
  for (; v; v &= v - 1) ++n;
  return n;
}

}  // namespace

void computeCensusCodes(const cv::Mat& grey, int cw, int ch, cv::Mat* codes) {
  codes->create(grey.rows, grey.cols, CV_64FC1);
  codes->setTo(0);
  const int rx = cw / 2, ry = ch / 2;
  for (int y = ry; y < grey.rows - ry; ++y) {
    uint64_t* out = codes->ptr<uint64_t>(y);
    for (int x = rx; x < grey.cols - rx; ++x) {
      const int centre = pixel(grey, y, x);
      uint64_t code = 0;
      int bit = 0;
      for (int dy = -ry; dy <= ry; ++dy) {
        for (int dx = -rx; dx <= rx; ++dx) {
          if (dy == 0 && dx == 0) continue;
          if (pixel(grey, y + dy, x + dx) < centre) code |= uint64_t(1) << bit;
          ++bit;
        }
      }
      out[x] = code;
    }
  }
}

Status computeReferenceCostVolumeEvidence(const cv::Mat& left_grey, const cv::Mat& right_grey,
                                          const MatcherOptions& o, MatchingEvidence* e) {
  Status s = validate(o);
  if (!s.ok()) return s;
  s = checkMatchingInput(left_grey, right_grey, o.window_size);
  if (!s.ok()) return s;
  const int W = left_grey.cols, H = left_grey.rows, r = o.window_size / 2;
  const int mx = costVolumeMarginX(o), my = costVolumeMarginY(o);
  if (W < 2 * mx + 1 || H < 2 * my + 1) return Status::Error("image smaller than the windows");
  const int dmin = o.min_disparity, D = o.disparity_range;
  const bool census = o.cost != MatchingCost::kSad, sad = o.cost != MatchingCost::kCensus;

  cv::Mat lf_buffer, rf_buffer, lcodes, rcodes;
  const cv::Mat lf = applyPrefilter(left_grey, o.prefilter, o.prefilter_cap, &lf_buffer);
  const cv::Mat rf = applyPrefilter(right_grey, o.prefilter, o.prefilter_cap, &rf_buffer);
  if (census) {
    computeCensusCodes(left_grey, o.census_width, o.census_height, &lcodes);
    computeCensusCodes(right_grey, o.census_width, o.census_height, &rcodes);
  }
  auto pixelCost = [&](int x, int y, int d) {
    int c = 0;
    if (census) c += popcount64(lcodes.ptr<uint64_t>(y)[x] ^ rcodes.ptr<uint64_t>(y)[x - d]);
    if (sad) c += std::abs(pixel8(lf, y, x) - pixel8(rf, y, x - d));
    return c;
  };
  auto isCandidate = [&](int x, int y) { return x >= mx && x < W - mx && y >= my && y < H - my; };
  auto searched = [&](int x, int d) { return x - d >= mx && x - d < W - mx; };

  // Window costs of the candidate pixels: C[(y * W + x) * D + i], d = dmin + i.
  std::vector<int> C(static_cast<size_t>(W) * H * D, 0);
  auto at = [&](int x, int y, int i) { return (static_cast<size_t>(y) * W + x) * D + i; };
  for (int y = my; y < H - my; ++y) {
    for (int x = mx; x < W - mx; ++x) {
      for (int i = 0; i < D; ++i) {
        const int d = dmin + i;
        if (!searched(x, d)) {
          C[at(x, y, i)] = maxWindowCost(o);
          continue;
        }
        int sum = 0;
        for (int v = -r; v <= r; ++v) {
          for (int u = -r; u <= r; ++u) sum += pixelCost(x + u, y + v, d);
        }
        C[at(x, y, i)] = sum;
      }
    }
  }

  // Aggregated costs.
  std::vector<int> S;
  const int paths = sgmPaths(o);
  if (paths == 0) {
    S = C;
  } else {
    S.assign(C.size(), 0);
    const int dirs[8][2] = {{1, 0}, {0, 1}, {1, 1}, {-1, 1}, {-1, 0}, {0, -1}, {-1, -1}, {1, -1}};
    std::vector<int> L(C.size(), 0);
    for (int p = 0; p < paths; ++p) {
      const int rx = dirs[p][0], ry = dirs[p][1];
      // Visit pixels so that every predecessor (x - rx, y - ry) comes first.
      const int ys = ry >= 0 ? 1 : -1, xs = rx >= 0 ? 1 : -1;
      for (int y = ys > 0 ? my : H - 1 - my; y >= my && y < H - my; y += ys) {
        for (int x = xs > 0 ? mx : W - 1 - mx; x >= mx && x < W - mx; x += xs) {
          const int qx = x - rx, qy = y - ry;
          if (!isCandidate(qx, qy)) {
            for (int i = 0; i < D; ++i) L[at(x, y, i)] = C[at(x, y, i)];
            continue;
          }
          int min_q = L[at(qx, qy, 0)];
          for (int i = 1; i < D; ++i) min_q = std::min(min_q, L[at(qx, qy, i)]);
          int p2 = o.sgm_p2;
          if (o.sgm_p2_gradient > 0) {
            const int g = std::abs(pixel8(left_grey, y, x) - pixel8(left_grey, qy, qx));
            p2 = o.sgm_p2 * o.sgm_p2_gradient / (o.sgm_p2_gradient + g);
          }
          p2 = std::max(o.sgm_p1, p2);
          for (int i = 0; i < D; ++i) {
            int best = std::min(L[at(qx, qy, i)], min_q + p2);
            if (i > 0) best = std::min(best, L[at(qx, qy, i - 1)] + o.sgm_p1);
            if (i + 1 < D) best = std::min(best, L[at(qx, qy, i + 1)] + o.sgm_p1);
            L[at(x, y, i)] = C[at(x, y, i)] + best - min_q;
          }
        }
      }
      for (size_t n = 0; n < S.size(); ++n) S[n] += L[n];
    }
  }

  // Winner-take-all.
  e->create(H, W);
  e->small_window_disparity.release();
  e->invalidateRows(0, H);
  e->texture.release();
  e->setProducer(o, "reference");
  for (int y = my; y < H - my; ++y) {
    std::vector<int> right_best(W, INT32_MAX), right_d(W, 0);
    for (int x = mx; x < W - mx; ++x) {
      int bi = -1;
      for (int i = 0; i < D; ++i) {
        if (!searched(x, dmin + i)) continue;
        const int c = S[at(x, y, i)];
        if (bi < 0 || c < S[at(x, y, bi)]) bi = i;
        const int xr = x - (dmin + i);
        if (c < right_best[xr]) right_best[xr] = c, right_d[xr] = dmin + i;
      }
      if (bi < 0) continue;
      int si = -1;
      for (int i = 0; i < D; ++i) {
        if (!searched(x, dmin + i) || std::abs(i - bi) <= 1) continue;
        if (si < 0 || S[at(x, y, i)] < S[at(x, y, si)]) si = i;
      }
      const int d = dmin + bi;
      const Cost best = S[at(x, y, bi)];
      e->best_disparity.at<int16_t>(y, x) = static_cast<int16_t>(d);
      e->best_cost.at<int32_t>(y, x) = best;
      if (si >= 0) {
        e->second_disparity.at<int16_t>(y, x) = static_cast<int16_t>(dmin + si);
        e->second_cost.at<int32_t>(y, x) = S[at(x, y, si)];
      }
      const Cost minus = bi > 0 && searched(x, d - 1) ? S[at(x, y, bi - 1)] : kMaxCost;
      const Cost plus = bi + 1 < D && searched(x, d + 1) ? S[at(x, y, bi + 1)] : kMaxCost;
      e->disparity.at<int16_t>(y, x) = refineSubpixel(d, minus, best, plus, o.subpixel);
    }
    for (int xr = 0; xr < W; ++xr) {
      if (right_best[xr] != INT32_MAX) e->right_disparity.at<int16_t>(y, xr) = static_cast<int16_t>(right_d[xr]);
    }
  }
  return Status::Ok();
}

}  // namespace embedded_stereo
