#include "embedded_stereo/core/confidence_options.h"

#include <cmath>
#include <sstream>

namespace embedded_stereo {
namespace {

constexpr FillStrategy kAllFillStrategies[] = {
    FillStrategy::kInvalidate, FillStrategy::kPrevious,  FillStrategy::kNearest,
    FillStrategy::kNearestDiagonal, FillStrategy::kWeighted, FillStrategy::kBackground};

// Appends "name value is out of range lo..hi" unless lo <= value <= hi (and finite).
template <typename T>
bool outOfRange(std::ostringstream& why, const char* name, T value, T lo, T hi,
                const char* note = "") {
  if (std::isfinite(static_cast<double>(value)) && value >= lo && value <= hi) return false;
  why << name << " " << value << " is out of range " << lo << ".." << hi << note;
  return true;
}

}  // namespace

const char* toString(FillStrategy f) {
  switch (f) {
    case FillStrategy::kInvalidate: return "invalidate";
    case FillStrategy::kPrevious: return "previous";
    case FillStrategy::kNearest: return "nearest";
    case FillStrategy::kNearestDiagonal: return "nearest_diagonal";
    case FillStrategy::kWeighted: return "weighted";
    case FillStrategy::kBackground: return "background";
  }
  return "?";
}

Status parseFillStrategy(const std::string& name, FillStrategy* out) {
  for (FillStrategy f : kAllFillStrategies) {
    if (name == toString(f)) {
      *out = f;
      return Status::Ok();
    }
  }
  return Status::Error("fill '" + name +
                       "' is unknown; use invalidate, previous, nearest, nearest_diagonal, "
                       "weighted or background");
}

Status validate(const ConfidenceOptions& o) {
  std::ostringstream why;
  bool bad = outOfRange(why, "left_right_max_diff", o.left_right_max_diff, 0, 64, " (pixels)") ||
             outOfRange(why, "uniqueness_ratio", o.uniqueness_ratio, 0.0, 10.0,
                        " (0.15 = 15 %)") ||
             outOfRange(why, "cost_low", o.cost_low, 0.0, 65535.0,
                        " (grey levels per window pixel)") ||
             outOfRange(why, "cost_high", o.cost_high, 0.0, 65535.0,
                        " (grey levels per window pixel)");
  if (!bad && o.cost_low > o.cost_high) {
    why << "cost_low " << o.cost_low << " is above cost_high " << o.cost_high
        << ": the kept band [cost_low, cost_high] would be empty";
    bad = true;
  }
  bad = bad ||
        outOfRange(why, "multi_window_max_diff", o.multi_window_max_diff, 0, 64, " (pixels)") ||
        outOfRange(why, "second_best_max_distance", o.second_best_max_distance, 0, 1024,
                   " (pixels)") ||
        outOfRange(why, "texture_threshold", o.texture_threshold, 0.0, 65535.0,
                   " (standard deviation, grey levels)") ||
        outOfRange(why, "speckle_size", o.speckle_size, 1, 10000000, " (pixels)") ||
        outOfRange(why, "speckle_range", o.speckle_range, 0.0, 1024.0, " (pixels)") ||
        outOfRange(why, "min_confidence", o.min_confidence, 0.0, 1.0);
  if (!bad) {
    bool known = false;
    for (FillStrategy f : kAllFillStrategies) known = known || f == o.fill;
    if (!known) {
      why << "fill " << static_cast<int>(o.fill) << " is not a fill strategy";
      bad = true;
    }
  }
  if (!bad && (o.fill_window_size < 3 || o.fill_window_size > 31 || o.fill_window_size % 2 == 0)) {
    why << "fill_window_size " << o.fill_window_size << " is invalid: it must be odd, 3..31";
  }
  const std::string message = why.str();
  return message.empty() ? Status::Ok() : Status::Error(message);
}

}  // namespace embedded_stereo
