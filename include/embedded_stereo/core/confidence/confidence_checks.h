// The per-pixel confidence checks of thesis ch. 6 (one .cpp each in src/core/confidence/).
// Scores are in [0, 1]; "distance" checks score 1 - distance / (threshold + 1).
#pragma once

#include <cmath>

#include "embedded_stereo/core/confidence/confidence_check.h"

namespace embedded_stereo {

// The cost thresholds per window pixel (grey levels) as integer window costs: a pixel fails
// when its best cost is below `low` or above `high`. The tolerance absorbs rounding of values
// such as 128 / 49 (thesis 128 for a 7x7 window).
struct CostThresholds {
  Cost low, high;
};
CostThresholds costThresholds(double low_per_pixel, double high_per_pixel, int window_size);

// Minimum-SAD window thresholds (thesis 6.5.2): passes if cost_low <= best_cost / window^2
// <= cost_high (grey levels per window pixel; compared as integer SAD bounds
// ceil(cost_low * window^2) and floor(cost_high * window^2), with a 1e-6 tolerance so that
// 128.0 / 49 means SAD 128). Score: (high - m) / (high - low) with m = best_cost / window^2
// (1 if high == low): a larger residual SAD is less trusted.
class CostThresholdCheck : public ConfidenceCheck {
 public:
  CostThresholdCheck(double cost_low, double cost_high) : low_(cost_low), high_(cost_high) {}
  const char* name() const override { return "cost_threshold"; }
  Status checkEvidence(const MatchingEvidence& evidence) const override;
  int evaluateRow(const MatchingEvidence& evidence, int y, const uint8_t* matched, uint8_t* keep,
                  float* score) const override;

 private:
  double low_, high_;
};

// Texture: passes if the left window's grey-level variance (evidence texture) >=
// threshold^2 (threshold: a standard deviation in grey levels of the input image; NaN
// variance fails). Score v / (v + threshold^2) (so >= 0.5 when it passes), 1 if the
// threshold is 0.
class TextureCheck : public ConfidenceCheck {
 public:
  explicit TextureCheck(double min_standard_deviation) : threshold_(min_standard_deviation) {}
  const char* name() const override { return "texture"; }
  void addRequest(EvidenceRequest* request) const override { request->texture = true; }
  Status checkEvidence(const MatchingEvidence& evidence) const override;
  int evaluateRow(const MatchingEvidence& evidence, int y, const uint8_t* matched, uint8_t* keep,
                  float* score) const override;

 private:
  double threshold_;
};

// Uniqueness: passes if second_cost * 4096 >= best_cost * (4096 + round(ratio * 4096)): the
// ratio to the nearest step of 1/4096, compared exactly in integers (the FPGA core's
// comparator, its UNIQUENESS_RATIO register). The single-precision comparison it replaces
// rejected a second best of exactly 1.2 times the best at 0.2 (1.2f > 1.2) and kept one of
// exactly 1.15 times at 0.15 (1.15f < 1.15); the rule keeps both, as it reads.
// No second candidate (second_cost == kMaxCost) passes with score 1.
// Score 1 - best_cost / second_cost, the relative cost gap (0 if both are 0: a perfect tie
// passes the rule but carries no confidence).
constexpr int kUniquenessRatioOne = 4096;
// round(ratio * kUniquenessRatioOne), the ratio's fixed-point form (ratios 0..10).
inline int uniquenessRatioSteps(double ratio) { return static_cast<int>(std::lround(ratio * kUniquenessRatioOne)); }
class UniquenessCheck : public ConfidenceCheck {
 public:
  explicit UniquenessCheck(double ratio) : ratio_(ratio) {}
  const char* name() const override { return "uniqueness"; }
  Status checkEvidence(const MatchingEvidence& evidence) const override;
  int evaluateRow(const MatchingEvidence& evidence, int y, const uint8_t* matched, uint8_t* keep,
                  float* score) const override;

 private:
  double ratio_;
};

// Second-best match distance (thesis 6.5.1): passes if |second_disparity - best_disparity|
// <= max_distance, score 1 - distance / (max_distance + 1); no second candidate
// (second_disparity invalid) passes with score 1.
class SecondBestCheck : public ConfidenceCheck {
 public:
  explicit SecondBestCheck(int max_distance) : max_distance_(max_distance) {}
  const char* name() const override { return "second_best"; }
  Status checkEvidence(const MatchingEvidence& evidence) const override;
  int evaluateRow(const MatchingEvidence& evidence, int y, const uint8_t* matched, uint8_t* keep,
                  float* score) const override;

 private:
  int max_distance_;
};

// Multi-window distance (thesis 6.4.1): passes if |small_window_disparity - best_disparity|
// <= max_diff, score 1 - diff / (max_diff + 1); an invalid small-window disparity fails.
class MultiWindowCheck : public ConfidenceCheck {
 public:
  explicit MultiWindowCheck(int max_diff) : max_diff_(max_diff) {}
  const char* name() const override { return "multi_window"; }
  void addRequest(EvidenceRequest* request) const override { request->small_window = true; }
  Status checkEvidence(const MatchingEvidence& evidence) const override;
  int evaluateRow(const MatchingEvidence& evidence, int y, const uint8_t* matched, uint8_t* keep,
                  float* score) const override;

 private:
  int max_diff_;
};

// Left-right correspondence (thesis 6.4.2): offset = right_disparity[y][x - d] - d with d the
// integer best disparity; passes if |offset| <= max_diff, score 1 - |offset| / (max_diff + 1).
// x - d outside the image or an invalid right disparity fails (offset invalid). Optionally writes the offset of every
// pixel (CV_16SC1 pixels, kInvalidDisparity16 where unmatched or not computable) into a plane
// set with setOffsetPlane() (must have the evidence's size; the caller sizes it).
class LeftRightCheck : public ConfidenceCheck {
 public:
  explicit LeftRightCheck(int max_diff) : max_diff_(max_diff) {}
  const char* name() const override { return "left_right"; }
  Status checkEvidence(const MatchingEvidence& evidence) const override;
  int evaluateRow(const MatchingEvidence& evidence, int y, const uint8_t* matched, uint8_t* keep,
                  float* score) const override;
  // Where to write offsets (nullptr: nowhere). Not owned.
  void setOffsetPlane(cv::Mat* offset) { offset_ = offset; }

 private:
  int max_diff_;
  cv::Mat* offset_ = nullptr;
};

}  // namespace embedded_stereo
