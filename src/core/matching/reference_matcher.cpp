// Brute-force reference of the matching rules in sad_matcher.h: every window summed directly.
#include <algorithm>
#include <vector>

#include "embedded_stereo/core/sad_matcher.h"
#include "embedded_stereo/core/subpixel.h"

namespace embedded_stereo {
namespace {

int pixel(const cv::Mat& m, int y, int x) {
  return m.depth() == CV_8U ? m.ptr<uint8_t>(y)[x] : m.ptr<uint16_t>(y)[x];
}

// Direct SAD of the window centred on left (x, y) against right (x - d, y).
Cost windowSad(const cv::Mat& l, const cv::Mat& r, int x, int y, int d, int radius) {
  Cost sum = 0;
  for (int j = -radius; j <= radius; ++j) {
    for (int i = -radius; i <= radius; ++i) {
      sum += std::abs(pixel(l, y + j, x + i) - pixel(r, y + j, x + i - d));
    }
  }
  return sum;
}

// Evidence of one window size (no texture plane). With `small` the small-window disparity
// too: the winner of the window 2 smaller among the same pixels and candidates.
void referencePass(const cv::Mat& left, const cv::Mat& right, const MatcherOptions& o,
                   int window, MatchingEvidence* e, cv::Mat* small) {
  const int W = left.cols, H = left.rows, r = window / 2;
  const int dmin = o.min_disparity, D = o.disparity_range;
  e->create(H, W);
  e->invalidateRows(0, H);
  if (small) {
    small->create(H, W, CV_16SC1);
    small->setTo(kInvalidDisparity16);
  }
  std::vector<Cost> volume(static_cast<size_t>(W) * D);  // costs of one row, kMaxCost = none
  for (int y = r; y < H - r; ++y) {
    std::fill(volume.begin(), volume.end(), kMaxCost);
    for (int x = r; x < W - r; ++x) {
      for (int k = 0; k < D; ++k) {
        const int xr = x - (dmin + k);
        if (xr >= r && xr <= W - 1 - r) volume[x * D + k] = windowSad(left, right, x, y, dmin + k, r);
      }
      int best = -1;
      for (int k = 0; k < D; ++k) {
        if (volume[x * D + k] != kMaxCost && (best < 0 || volume[x * D + k] < volume[x * D + best])) best = k;
      }
      if (best < 0) continue;
      if (small) {
        int small_best = -1;
        Cost small_cost = kMaxCost;
        for (int k = 0; k < D; ++k) {
          if (volume[x * D + k] == kMaxCost) continue;
          const Cost c = windowSad(left, right, x, y, dmin + k, r - 1);
          if (c < small_cost) small_best = k, small_cost = c;
        }
        small->ptr<int16_t>(y)[x] = static_cast<int16_t>(dmin + small_best);
      }
      int second = -1;
      for (int k = 0; k < D; ++k) {
        if (std::abs(k - best) <= 1 || volume[x * D + k] == kMaxCost) continue;
        if (second < 0 || volume[x * D + k] < volume[x * D + second]) second = k;
      }
      const Cost c0 = volume[x * D + best];
      const Cost cm = best > 0 ? volume[x * D + best - 1] : kMaxCost;
      const Cost cp = best + 1 < D ? volume[x * D + best + 1] : kMaxCost;
      e->best_disparity.ptr<int16_t>(y)[x] = static_cast<int16_t>(dmin + best);
      e->best_cost.ptr<int32_t>(y)[x] = c0;
      e->disparity.ptr<int16_t>(y)[x] = refineSubpixel(dmin + best, cm, c0, cp, o.subpixel);
      if (second >= 0) {
        e->second_disparity.ptr<int16_t>(y)[x] = static_cast<int16_t>(dmin + second);
        e->second_cost.ptr<int32_t>(y)[x] = volume[x * D + second];
      }
    }
    for (int xr = 0; xr < W; ++xr) {
      int best = -1;
      Cost best_cost = kMaxCost;
      for (int k = 0; k < D; ++k) {
        const int x = xr + dmin + k;
        if (x < 0 || x >= W) continue;
        const Cost c = volume[x * D + k];
        if (c != kMaxCost && c < best_cost) best = k, best_cost = c;
      }
      if (best >= 0) e->right_disparity.ptr<int16_t>(y)[xr] = static_cast<int16_t>(dmin + best);
    }
  }
}

}  // namespace

Status computeReferenceEvidence(const cv::Mat& left, const cv::Mat& right,
                                const MatcherOptions& options, const EvidenceRequest& request,
                                MatchingEvidence* evidence) {
  Status s = validate(options);
  if (!s.ok()) return s;
  s = checkMatchingInput(left, right, options.window_size);
  if (!s.ok()) return s;
  if (request.small_window && options.window_size < 5) {
    return Status::Error("the small-window plane needs window_size >= 5");
  }
  referencePass(left, right, options, options.window_size, evidence,
                request.small_window ? &evidence->small_window_disparity : nullptr);
  if (!request.small_window) evidence->small_window_disparity.release();
  evidence->setProducer(options, "reference");
  if (request.texture) computeWindowVariance(left, options.window_size, &evidence->texture);
  return Status::Ok();
}

}  // namespace embedded_stereo
