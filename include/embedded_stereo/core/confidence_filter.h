// Turns matching evidence into the final disparity and a per-pixel confidence (thesis ch. 6).
// Each check is switchable (ConfidenceOptions); later methods and fill strategies plug in as
// further checks / fill steps without changing this interface.
//
// Order of one apply():
//  1. matched pixels: evidence.disparity and best_disparity valid;
//  2. per-pixel checks (ConfidenceCheck), fixed order: cost_threshold, texture, uniqueness,
//     second_best, multi_window, left_right; every check sees every matched pixel;
//  3. confidence c = kMinMeasuredConfidence + (1 - kMinMeasuredConfidence) * prod(scores)
//     for pixels that pass every check (confidence_levels.h), 0 otherwise;
//  4. min_confidence: pixels with c < min_confidence are rejected ("min_confidence");
//  5. speckle filter on the kept pixels ("speckle");
//  6. fill: every pixel still without a disparity (rejected or never matched) gets the fill
//     strategy's value where it finds one; its confidence becomes kFilledConfidence and
//     filledMask() marks it.
#pragma once

#include <memory>
#include <string>
#include <utility>
#include <vector>

#include <opencv2/core.hpp>

#include "embedded_stereo/core/confidence/confidence_levels.h"
#include "embedded_stereo/core/confidence_options.h"
#include "embedded_stereo/core/matching_evidence.h"
#include "embedded_stereo/core/status.h"

namespace embedded_stereo {

// What one apply() did.
struct ConfidenceStatistics {
  int pixels = 0;   // pixels in the image
  int matched = 0;  // pixels with a disparity in the evidence
  int valid = 0;    // pixels with a disparity in the output
  int filled = 0;   // output pixels produced by the fill strategy
  // Rejections per check, in a fixed order (a pixel counts for every check it fails).
  // Enabled checks only, in this order: the per-pixel checks (cost_threshold, texture,
  // uniqueness, second_best, multi_window, left_right; counted among matched pixels), then
  // "min_confidence" when min_confidence > 0 (pixels that passed every check but were below
  // it), then "speckle" (kept pixels the speckle filter removed).
  std::vector<std::pair<std::string, int>> rejected;
  int measured = 0;  // output pixels kept from the evidence (valid - filled)
};

class ConfidenceFilter {
 public:
  ConfidenceFilter();
  ~ConfidenceFilter();
  // Copies take the options; each filter has its own work buffers.
  ConfidenceFilter(const ConfidenceFilter& other);
  ConfidenceFilter& operator=(const ConfidenceFilter& other);

  // Validates (validate()) and applies; on error the previous options stay.
  Status setOptions(const ConfidenceOptions& options);
  const ConfidenceOptions& options() const { return options_; }
  // Optional evidence planes the enabled checks need from the backend.
  EvidenceRequest evidenceRequest() const;

  // disparity: CV_32FC1 pixel disparities (NaN = invalid), subpixel as in the evidence.
  // confidence: CV_32FC1 in [0, 1], 0 where invalid. Buffers are reused (no allocation per
  // frame once sized). Fails if a check needs an evidence plane that is missing.
  Status apply(const MatchingEvidence& evidence, cv::Mat* disparity, cv::Mat* confidence,
               ConfidenceStatistics* statistics);

  // CV_8UC1 of the last apply(): 255 where the output disparity was filled, 0 elsewhere.
  const cv::Mat& filledMask() const;
  // CV_16SC1 of the last apply() when left_right_check is on (empty otherwise): the
  // left-right offset right_disparity[y][x - d] - d in pixels, kInvalidDisparity16 where
  // unmatched or not computable (x - d outside the image, right disparity invalid).
  const cv::Mat& leftRightOffset() const;

 private:
  struct Workspace;
  ConfidenceOptions options_;
  cv::Mat reject_;  // per-pixel work buffer (CV_8UC1 keep mask: != 0 = kept)
  std::unique_ptr<Workspace> workspace_;
};

}  // namespace embedded_stereo
