#include "embedded_stereo/core/confidence_filter.h"

#include <algorithm>
#include <array>
#include <atomic>
#include <cmath>
#include <cstring>

#include "embedded_stereo/core/confidence/confidence_check.h"
#include "embedded_stereo/core/confidence/confidence_checks.h"
#include "embedded_stereo/core/confidence/disparity_fill.h"
#include "embedded_stereo/core/confidence/speckle_filter.h"
#include "embedded_stereo/core/row_dispatch.h"

namespace embedded_stereo {

struct ConfidenceFilter::Workspace {
  std::vector<std::unique_ptr<ConfidenceCheck>> checks;  // enabled per-pixel checks, in order
  LeftRightCheck* left_right = nullptr;                  // among `checks`, if enabled
  cv::Mat matched;  // CV_8UC1: evidence has a disparity
  cv::Mat offset;   // CV_16SC1: left-right offset
  cv::Mat filled;   // CV_8UC1: 255 = filled
  SpeckleFilter speckle;
  DisparityFill fill;

  void build(const ConfidenceOptions& options) {
    checks = makeConfidenceChecks(options);
    left_right = nullptr;
    for (auto& check : checks) {
      if (auto* lr = dynamic_cast<LeftRightCheck*>(check.get())) {
        lr->setOffsetPlane(&offset);
        left_right = lr;
      }
    }
    if (left_right == nullptr) offset.release();
  }
};

namespace {
constexpr size_t kMaxChecks = 16;

// matched = keep = evidence has a disparity; score = 1. Returns the matched count.
EMBEDDED_STEREO_ROW_CLONES
int initialiseRow(const int16_t* __restrict fixed, const int16_t* __restrict best, int cols,
                  uint8_t* __restrict matched, uint8_t* __restrict keep, float* __restrict score) {
  int count = 0;
  for (int x = 0; x < cols; ++x) {
    const int m = (fixed[x] != kInvalidDisparity16) & (best[x] != kInvalidDisparity16);
    matched[x] = keep[x] = static_cast<uint8_t>(m);
    score[x] = 1.0f;
    count += m;
  }
  return count;
}

// Score product -> confidence, min_confidence, and the float disparity of the kept pixels.
// Selects are integer/bitwise (float ?: blocks vectorisation under trapping math). Returns
// the kept count; adds the pixels rejected by min_confidence to *below.
EMBEDDED_STEREO_ROW_CLONES
int finishRow(const int16_t* __restrict fixed, int cols, float min_confidence,
              uint8_t* __restrict keep, float* __restrict confidence, float* __restrict out,
              int* below) {
  const float scale = 1.0f / kSubpixelScale;
  const float nan = kInvalidDisparity;
  uint32_t nan_bits;
  std::memcpy(&nan_bits, &nan, sizeof nan_bits);
  int kept_count = 0, below_count = 0;
  for (int x = 0; x < cols; ++x) {
    const float c = kMinMeasuredConfidence + (1.0f - kMinMeasuredConfidence) * confidence[x];
    const int too_low = keep[x] & (c < min_confidence);
    const int kept = keep[x] & (too_low ^ 1);
    keep[x] = static_cast<uint8_t>(kept);
    below_count += too_low;
    kept_count += kept;
    const uint32_t mask = 0u - static_cast<uint32_t>(kept);
    uint32_t c_bits, d_bits;
    const float d = static_cast<float>(fixed[x]) * scale;
    std::memcpy(&c_bits, &c, sizeof c_bits);
    std::memcpy(&d_bits, &d, sizeof d_bits);
    c_bits &= mask;  // 0.0f where rejected
    d_bits = (d_bits & mask) | (nan_bits & ~mask);
    std::memcpy(&confidence[x], &c_bits, sizeof c_bits);
    std::memcpy(&out[x], &d_bits, sizeof d_bits);
  }
  *below += below_count;
  return kept_count;
}

}  // namespace

ConfidenceFilter::ConfidenceFilter() : workspace_(std::make_unique<Workspace>()) {
  workspace_->build(options_);
}

ConfidenceFilter::~ConfidenceFilter() = default;

ConfidenceFilter::ConfidenceFilter(const ConfidenceFilter& other)
    : options_(other.options_), workspace_(std::make_unique<Workspace>()) {
  workspace_->build(options_);
}

ConfidenceFilter& ConfidenceFilter::operator=(const ConfidenceFilter& other) {
  if (this != &other) {
    options_ = other.options_;
    workspace_->build(options_);
  }
  return *this;
}

Status ConfidenceFilter::setOptions(const ConfidenceOptions& options) {
  Status s = validate(options);
  if (!s.ok()) return s;
  options_ = options;
  workspace_->build(options_);
  return Status::Ok();
}

EvidenceRequest ConfidenceFilter::evidenceRequest() const {
  EvidenceRequest request;
  for (const auto& check : workspace_->checks) check->addRequest(&request);
  return request;
}

const cv::Mat& ConfidenceFilter::filledMask() const { return workspace_->filled; }
const cv::Mat& ConfidenceFilter::leftRightOffset() const { return workspace_->offset; }

Status ConfidenceFilter::apply(const MatchingEvidence& e, cv::Mat* disparity, cv::Mat* confidence,
                               ConfidenceStatistics* statistics) {
  if (disparity == nullptr || confidence == nullptr || statistics == nullptr) {
    return Status::Error("ConfidenceFilter::apply needs disparity, confidence and statistics outputs");
  }
  if (e.best_disparity.empty() || e.best_disparity.type() != CV_16SC1) {
    return Status::Error("evidence has no best_disparity plane (CV_16SC1)");
  }
  const cv::Size size = e.size();
  Status s = checkEvidencePlane(e.disparity, "disparity", size, CV_16SC1, "confidence filter");
  for (size_t i = 0; s.ok() && i < workspace_->checks.size(); ++i) {
    s = workspace_->checks[i]->checkEvidence(e);
  }
  if (!s.ok()) return s;
  Workspace& w = *workspace_;
  const int rows = size.height, cols = size.width;
  disparity->create(size, CV_32FC1);
  confidence->create(size, CV_32FC1);
  reject_.create(size, CV_8UC1);
  w.matched.create(size, CV_8UC1);
  if (w.left_right != nullptr) w.offset.create(size, CV_16SC1);
  const size_t check_count = std::min(w.checks.size(), kMaxChecks);

  std::array<std::atomic<int>, kMaxChecks> failed{};
  std::atomic<int> matched_total{0}, kept_total{0}, below_min_total{0};
  const float min_confidence = static_cast<float>(options_.min_confidence);
  const int stripes = std::max(1, std::min(rows, cv::getNumThreads() * 4));
  cv::parallel_for_(cv::Range(0, rows), [&](const cv::Range& range) {
    std::array<int, kMaxChecks> local_failed{};
    int local_matched = 0, local_kept = 0, local_below = 0;
    for (int y = range.start; y < range.end; ++y) {
      local_matched += initialiseRow(e.disparity.ptr<int16_t>(y), e.best_disparity.ptr<int16_t>(y),
                                     cols, w.matched.ptr<uint8_t>(y), reject_.ptr<uint8_t>(y),
                                     confidence->ptr<float>(y));
      for (size_t i = 0; i < check_count; ++i) {
        local_failed[i] += w.checks[i]->evaluateRow(e, y, w.matched.ptr<uint8_t>(y),
                                                    reject_.ptr<uint8_t>(y),
                                                    confidence->ptr<float>(y));
      }
      local_kept += finishRow(e.disparity.ptr<int16_t>(y), cols, min_confidence,
                              reject_.ptr<uint8_t>(y), confidence->ptr<float>(y),
                              disparity->ptr<float>(y), &local_below);
    }
    for (size_t i = 0; i < check_count; ++i) failed[i] += local_failed[i];
    matched_total += local_matched;
    kept_total += local_kept;
    below_min_total += local_below;
  }, stripes);

  int kept = kept_total.load();
  int speckle_removed = 0;
  if (options_.speckle_check) {
    const int max_diff = static_cast<int>(std::lround(options_.speckle_range * kSubpixelScale));
    speckle_removed = w.speckle.apply(e.disparity, options_.speckle_size, max_diff, &reject_);
    if (speckle_removed > 0) {
      for (int y = 0; y < rows; ++y) {
        const uint8_t* keep = reject_.ptr<uint8_t>(y);
        float* conf = confidence->ptr<float>(y);
        float* out = disparity->ptr<float>(y);
        for (int x = 0; x < cols; ++x) {
          if (!keep[x]) {
            conf[x] = kInvalidConfidence;
            out[x] = kInvalidDisparity;
          }
        }
      }
    }
    kept -= speckle_removed;
  }

  const int filled = w.fill.apply(options_.fill, options_.fill_window_size, reject_, disparity,
                                  &w.filled);
  if (filled > 0) confidence->setTo(kFilledConfidence, w.filled);

  statistics->pixels = rows * cols;
  statistics->matched = matched_total.load();
  statistics->measured = kept;
  statistics->filled = filled;
  statistics->valid = kept + filled;
  statistics->rejected.clear();
  for (size_t i = 0; i < check_count; ++i) {
    statistics->rejected.emplace_back(w.checks[i]->name(), failed[i].load());
  }
  if (options_.min_confidence > 0.0) {
    statistics->rejected.emplace_back("min_confidence", below_min_total.load());
  }
  if (options_.speckle_check) statistics->rejected.emplace_back("speckle", speckle_removed);
  return Status::Ok();
}

}  // namespace embedded_stereo
