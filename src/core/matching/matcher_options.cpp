#include "embedded_stereo/core/matcher_options.h"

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
  if (o.window_size < 3 || o.window_size > 21 || o.window_size % 2 == 0) {
    why << "window_size " << o.window_size << " is invalid: it must be odd, 3..21";
  } else if (o.min_disparity < -1024 || o.min_disparity > 1024) {
    why << "min_disparity " << o.min_disparity << " is out of range -1024..1024";
  } else if (o.disparity_range < 1 || o.disparity_range > 1024) {
    why << "disparity_range " << o.disparity_range << " is out of range 1..1024";
  } else if (o.prefilter_cap < 1 || o.prefilter_cap > 63) {
    why << "prefilter_cap " << o.prefilter_cap << " is out of range 1..63";
  } else if (o.threads < 0 || o.threads > 256) {
    why << "threads " << o.threads << " is out of range 0..256 (0 = all cores)";
  }
  const std::string message = why.str();
  return message.empty() ? Status::Ok() : Status::Error(message);
}

}  // namespace embedded_stereo
