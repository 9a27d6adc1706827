#include "embedded_stereo/core/matcher_options.h"

#include <algorithm>
#include <sstream>

namespace embedded_stereo {

const char* toString(Prefilter p) {
  switch (p) {
    case Prefilter::kNone: return "none";
    case Prefilter::kGaussian: return "gaussian";
    case Prefilter::kLoG: return "log";
    case Prefilter::kSobelX: return "xsobel";
  }
  return "?";
}

const char* toString(Subpixel s) {
  switch (s) {
    case Subpixel::kOff: return "off";
    case Subpixel::kEquiangular: return "equiangular";
    case Subpixel::kParabola: return "parabola";
  }
  return "?";
}

const char* toString(MatchingCost c) {
  switch (c) {
    case MatchingCost::kSad: return "sad";
    case MatchingCost::kCensus: return "census";
    case MatchingCost::kCensusSad: return "census_sad";
  }
  return "?";
}

const char* toString(Aggregation a) {
  switch (a) {
    case Aggregation::kWindow: return "window";
    case Aggregation::kSgm4: return "sgm4";
    case Aggregation::kSgm8: return "sgm8";
  }
  return "?";
}

Status parseMatchingCost(const std::string& name, MatchingCost* out) {
  for (MatchingCost c : {MatchingCost::kSad, MatchingCost::kCensus, MatchingCost::kCensusSad}) {
    if (name == toString(c)) {
      *out = c;
      return Status::Ok();
    }
  }
  return Status::Error("cost '" + name + "' is unknown; use sad, census or census_sad");
}

Status parseAggregation(const std::string& name, Aggregation* out) {
  for (Aggregation a : {Aggregation::kWindow, Aggregation::kSgm4, Aggregation::kSgm8}) {
    if (name == toString(a)) {
      *out = a;
      return Status::Ok();
    }
  }
  return Status::Error("aggregation '" + name + "' is unknown; use window, sgm4 or sgm8");
}

int maxPixelCost(const MatcherOptions& o) {
  const int census = o.census_width * o.census_height - 1;
  const int sad = o.prefilter == Prefilter::kSobelX ? 2 * o.prefilter_cap : 255;
  switch (o.cost) {
    case MatchingCost::kSad: return sad;
    case MatchingCost::kCensus: return census;
    case MatchingCost::kCensusSad: return census + sad;
  }
  return sad;
}

int maxWindowCost(const MatcherOptions& o) { return maxPixelCost(o) * o.window_size * o.window_size; }

int sgmPaths(const MatcherOptions& o) {
  switch (o.aggregation) {
    case Aggregation::kWindow: return 0;
    case Aggregation::kSgm4: return 4;
    case Aggregation::kSgm8: return 8;
  }
  return 0;
}

Status parsePrefilter(const std::string& name, Prefilter* out) {
  for (Prefilter p : {Prefilter::kNone, Prefilter::kGaussian, Prefilter::kLoG, Prefilter::kSobelX}) {
    if (name == toString(p)) {
      *out = p;
      return Status::Ok();
    }
  }
  return Status::Error("prefilter '" + name + "' is unknown; use none, gaussian, log or xsobel");
}

Status parseSubpixel(const std::string& name, Subpixel* out) {
  for (Subpixel s : {Subpixel::kOff, Subpixel::kEquiangular, Subpixel::kParabola}) {
    if (name == toString(s)) {
      *out = s;
      return Status::Ok();
    }
  }
  return Status::Error("subpixel '" + name + "' is unknown; use off, equiangular or parabola");
}

Status validate(const MatcherOptions& o) {
  std::ostringstream why;
  const bool census = o.cost != MatchingCost::kSad;
  if (o.window_size == 1 && usesBlockMatcher(o)) {
    why << "window_size 1 needs a census cost or semi-global aggregation; SAD over the "
           "window needs an odd size 3..21";
  } else if (o.window_size < 1 || o.window_size > 21 || o.window_size % 2 == 0) {
    why << "window_size " << o.window_size << " is invalid: it must be odd, 3..21 (or 1 with "
           "a census cost or semi-global aggregation)";
  } else if (o.min_disparity < -1024 || o.min_disparity > 1024) {
    why << "min_disparity " << o.min_disparity << " is out of range -1024..1024";
  } else if (o.disparity_range < 1 || o.disparity_range > 1024) {
    why << "disparity_range " << o.disparity_range << " is out of range 1..1024";
  } else if (o.prefilter_cap < 1 || o.prefilter_cap > 63) {
    why << "prefilter_cap " << o.prefilter_cap << " is out of range 1..63";
  } else if (o.threads < 0 || o.threads > 256) {
    why << "threads " << o.threads << " is out of range 0..256 (0 = all cores)";
  } else if (census && (o.census_width < 3 || o.census_width > 9 || o.census_width % 2 == 0 ||
                        o.census_height < 3 || o.census_height > 9 || o.census_height % 2 == 0 ||
                        o.census_width * o.census_height > 65)) {
    why << "census window " << o.census_width << "x" << o.census_height
        << " is invalid: odd sides 3..9 of at most 65 pixels (up to 9x7 or 7x9)";
  } else if (o.sgm_p1 < 0 || o.sgm_p2 > 8191 || o.sgm_p1 >= o.sgm_p2) {
    why << "sgm_p1 " << o.sgm_p1 << " and sgm_p2 " << o.sgm_p2
        << " are invalid: 0 <= sgm_p1 < sgm_p2 <= 8191";
  } else if (o.sgm_p2_gradient < 0 || o.sgm_p2_gradient > 255) {
    why << "sgm_p2_gradient " << o.sgm_p2_gradient << " is out of range 0..255 (0 = fixed P2)";
  } else if (!usesBlockMatcher(o)) {
    // 16-bit costs: a window sum, a path cost (at most a window sum + P2, and the P2 step from
    // the path's minimum) and the sum over paths all fit without saturating.
    const int window = maxWindowCost(o), paths = std::max(1, sgmPaths(o));
    const int p2 = paths > 1 ? o.sgm_p2 : 0;
    if (window + 2 * p2 > 0xFFFF || static_cast<long>(paths) * (window + p2) > 0xFFFE) {
      why << "costs of " << maxPixelCost(o) << " a pixel over a " << o.window_size << "x"
          << o.window_size << " window (" << window << ")" << (paths > 1 ? " plus sgm_p2 over " : "")
          << (paths > 1 ? std::to_string(paths) + " paths" : std::string())
          << " do not fit 16 bits; use a smaller window, a lower prefilter_cap or a smaller sgm_p2";
    }
  }
  const std::string message = why.str();
  return message.empty() ? Status::Ok() : Status::Error(message);
}

}  // namespace embedded_stereo
