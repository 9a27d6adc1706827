// The interface every per-pixel confidence check implements (thesis ch. 6), and the factory
// that builds the enabled checks of a ConfidenceOptions in the filter's fixed order.
#pragma once

#include <cstdint>
#include <memory>
#include <vector>

#include "embedded_stereo/core/confidence_options.h"
#include "embedded_stereo/core/matching_evidence.h"
#include "embedded_stereo/core/status.h"

namespace embedded_stereo {

// One confidence check: from the evidence of a pixel, pass/fail and a score in [0, 1]
// (1 = strongest support). Stateless apart from its parameters; safe to call from several
// threads on different rows.
class ConfidenceCheck {
 public:
  virtual ~ConfidenceCheck() = default;
  // Stable name used in statistics and tables ("left_right", "uniqueness", ...).
  virtual const char* name() const = 0;
  // Adds the optional evidence planes the check reads to `request`.
  virtual void addRequest(EvidenceRequest* request) const { (void)request; }
  // Ok if the evidence holds every plane the check reads, with the size of
  // evidence.best_disparity and the documented type; otherwise names the missing plane.
  virtual Status checkEvidence(const MatchingEvidence& evidence) const = 0;
  // Evaluates row y. For each x with matched[x] != 0 that fails, keep[x] = 0 (keep and
  // matched hold 0 or 1); score[x] is multiplied by the pixel's score in [0, 1] (its value
  // is meaningful only where keep stays 1: the filter discards it elsewhere). keep is never
  // set where matched[x] == 0. Returns the number of matched pixels of the row that fail
  // (whatever keep[x] was). Loops are branch-free so that compilers vectorise them.
  // Requires checkEvidence(evidence).ok().
  virtual int evaluateRow(const MatchingEvidence& evidence, int y, const uint8_t* matched,
                          uint8_t* keep, float* score) const = 0;
};

// The enabled per-pixel checks of `options`, in the filter's fixed order: cost_threshold,
// texture, uniqueness, second_best, multi_window, left_right. (The speckle filter is a
// region operation and runs separately.) `options` must be valid.
std::vector<std::unique_ptr<ConfidenceCheck>> makeConfidenceChecks(const ConfidenceOptions& options);

// Ok if `plane` is non-empty, of `size` and of `type`; otherwise an error naming the plane
// and what the check `check` needs it for.
Status checkEvidencePlane(const cv::Mat& plane, const char* plane_name, cv::Size size, int type,
                          const char* check);

}  // namespace embedded_stereo
