// The affine correction's matrices, plausibility checks and YAML file (see affine_correction.h).
#include "embedded_stereo/core/rectification/affine_correction.h"

#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include <yaml-cpp/yaml.h>

namespace embedded_stereo {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kMaxRollDegrees = 15.0;
constexpr double kMinScale = 0.8, kMaxScale = 1.25;
constexpr size_t kMaxFileBytes = 1 << 20;  // a correction file is a few hundred bytes

// The keys of the file, in the order they are written.
struct Key {
  const char* name;
  double AffineCorrection::*field;
  const char* comment;
};
const Key kKeys[] = {
    {"roll_degrees", &AffineCorrection::roll_degrees,
     "rotation of the right image about the centre, degrees (+ = clockwise on screen)"},
    {"tx", &AffineCorrection::tx, "pixels added to the rectified right x (disparity changes by -tx)"},
    {"ty", &AffineCorrection::ty, "pixels added to the rectified right y"},
    {"scale", &AffineCorrection::scale, "scale of the right image about the centre, 1 = none"},
    {"centre_x", &AffineCorrection::centre_x, "centre of rotation and scale, pixels; < 0 = (width - 1) / 2"},
    {"centre_y", &AffineCorrection::centre_y, "centre of rotation and scale, pixels; < 0 = (height - 1) / 2"},
};

std::string formatNumber(double value) {
  char buffer[64];
  const auto result = std::to_chars(buffer, buffer + sizeof(buffer), value);
  return std::string(buffer, result.ptr);
}

// A finite number written as a plain YAML scalar; false for anything else.
bool parseNumber(const YAML::Node& node, double* value) {
  if (!node.IsScalar()) return false;
  const std::string& text = node.Scalar();
  if (text.empty()) return false;
  char* end = nullptr;
  const double parsed = std::strtod(text.c_str(), &end);
  if (end != text.c_str() + text.size() || !std::isfinite(parsed)) return false;
  *value = parsed;
  return true;
}

// Whether `text` holds a second YAML document (a "---" line after content, or content after a
// "..." line): YAML::Load would silently read the first only. (Counting documents with
// yaml-cpp's parser can loop forever on some inputs in yaml-cpp 0.7, hence the line scan; the
// correction file is flat, so a marker can only be at the start of a line.)
bool holdsSeveralDocuments(const std::string& text) {
  std::istringstream lines(text);
  std::string line;
  bool content = false, ended = false;
  while (std::getline(lines, line)) {
    const auto first = line.find_first_not_of(" \t\r");
    if (first == std::string::npos || line[first] == '#') continue;
    const bool start_marker = line.compare(0, 3, "---") == 0 && (line.size() == 3 || std::isspace(static_cast<unsigned char>(line[3])));
    const bool end_marker = line.compare(0, 3, "...") == 0 && (line.size() == 3 || std::isspace(static_cast<unsigned char>(line[3])));
    if (start_marker) {
      if (content || ended) return true;
      continue;
    }
    if (end_marker) {
      ended = true;
      continue;
    }
    if (ended) return true;
    content = true;
  }
  return false;
}

}  // namespace

cv::Point2d affineCentre(const AffineCorrection& correction, const cv::Size& size) {
  return {correction.centre_x < 0 ? (size.width - 1) * 0.5 : correction.centre_x,
          correction.centre_y < 0 ? (size.height - 1) * 0.5 : correction.centre_y};
}

cv::Matx23d affineForwardMatrix(const AffineCorrection& correction, const cv::Size& size) {
  const cv::Point2d c = affineCentre(correction, size);
  const double angle = correction.roll_degrees * kPi / 180.0;
  const double a = correction.scale * std::cos(angle), b = correction.scale * std::sin(angle);
  // p' = [a -b; b a] (p - c) + c + t
  return {a, -b, c.x - a * c.x + b * c.y + correction.tx,
          b, a, c.y - b * c.x - a * c.y + correction.ty};
}

cv::Matx23d affineInverseMatrix(const AffineCorrection& correction, const cv::Size& size) {
  const cv::Point2d c = affineCentre(correction, size);
  const double angle = correction.roll_degrees * kPi / 180.0;
  const double a = std::cos(angle) / correction.scale, b = std::sin(angle) / correction.scale;
  // p = [a b; -b a] (p' - c - t) + c
  const double ux = c.x + correction.tx, uy = c.y + correction.ty;
  return {a, b, c.x - a * ux - b * uy,
          -b, a, c.y + b * ux - a * uy};
}

Status checkAffineCorrection(const AffineCorrection& correction, const cv::Size& size) {
  for (const Key& key : kKeys) {
    if (!std::isfinite(correction.*key.field)) {
      return Status::Error(std::string("affine correction: ") + key.name + " is not a finite number");
    }
  }
  if (std::abs(correction.roll_degrees) > kMaxRollDegrees) {
    return Status::Error("affine correction: roll_degrees " + formatNumber(correction.roll_degrees) +
                         " is beyond +-15 degrees, too large for affine rectification (calibrate the rig)");
  }
  if (!(correction.scale >= kMinScale && correction.scale <= kMaxScale)) {
    return Status::Error("affine correction: scale " + formatNumber(correction.scale) +
                         " is outside [0.8, 1.25]");
  }
  if (size.width < 0 || size.height < 0 || (size.width == 0) != (size.height == 0)) {
    return Status::Error("affine correction: image size " + std::to_string(size.width) + "x" +
                         std::to_string(size.height) + " is not valid");
  }
  if (size.empty()) return Status::Ok();
  if (std::abs(correction.tx) > size.width / 4.0) {
    return Status::Error("affine correction: |tx| " + formatNumber(correction.tx) +
                         " exceeds a quarter of the image width " + std::to_string(size.width));
  }
  if (std::abs(correction.ty) > size.height / 4.0) {
    return Status::Error("affine correction: |ty| " + formatNumber(correction.ty) +
                         " exceeds a quarter of the image height " + std::to_string(size.height));
  }
  if (correction.centre_x >= 0 && correction.centre_x > size.width - 1) {
    return Status::Error("affine correction: centre_x " + formatNumber(correction.centre_x) +
                         " is outside the image of width " + std::to_string(size.width));
  }
  if (correction.centre_y >= 0 && correction.centre_y > size.height - 1) {
    return Status::Error("affine correction: centre_y " + formatNumber(correction.centre_y) +
                         " is outside the image of height " + std::to_string(size.height));
  }
  return Status::Ok();
}

Status parseAffineCorrection(const std::string& yaml_text, AffineCorrection* correction) {
  if (correction == nullptr) return Status::Error("affine correction: no output given");
  if (holdsSeveralDocuments(yaml_text)) {
    return Status::Error("affine correction: the text holds more than one YAML document (--- separated); it must hold one");
  }
  YAML::Node root;
  try {
    root = YAML::Load(yaml_text);
  } catch (const YAML::Exception& e) {
    return Status::Error(std::string("affine correction: not valid YAML: ") + e.what());
  }
  if (root.IsNull()) return Status::Error("affine correction: the document is empty (expected keys roll_degrees, tx, ty, scale, centre_x, centre_y)");
  if (!root.IsMap()) return Status::Error("affine correction: the document is not a mapping of keys to numbers");
  AffineCorrection parsed;
  std::set<std::string> seen;
  for (const auto& entry : root) {
    if (!entry.first.IsScalar()) return Status::Error("affine correction: a key is not a plain name");
    const std::string name = entry.first.Scalar();
    const Key* key = nullptr;
    for (const Key& k : kKeys) {
      if (name == k.name) key = &k;
    }
    if (key == nullptr) {
      return Status::Error("affine correction: unknown key '" + name +
                           "' (known: roll_degrees, tx, ty, scale, centre_x, centre_y)");
    }
    if (!seen.insert(name).second) return Status::Error("affine correction: key '" + name + "' appears twice");
    if (!parseNumber(entry.second, &(parsed.*key->field))) {
      return Status::Error("affine correction: '" + name + "' is not a finite number");
    }
  }
  const Status plausible = checkAffineCorrection(parsed, cv::Size());
  if (!plausible.ok()) return plausible;
  *correction = parsed;
  return Status::Ok();
}

Status readAffineCorrection(const std::string& path, AffineCorrection* correction) {
  std::error_code error;
  if (std::filesystem::is_directory(path, error)) {
    return Status::Error("affine correction: '" + path + "' is a directory, not a file");
  }
  std::ifstream file(path, std::ios::binary);
  if (!file) return Status::Error("affine correction: cannot open '" + path + "'");
  std::string text;
  char buffer[4096];
  while (file.read(buffer, sizeof(buffer)) || file.gcount() > 0) {
    text.append(buffer, static_cast<size_t>(file.gcount()));
    if (text.size() > kMaxFileBytes) {
      return Status::Error("affine correction: '" + path + "' is larger than 1 MiB, not a correction file");
    }
  }
  if (file.bad()) return Status::Error("affine correction: cannot read '" + path + "'");
  const Status parsed = parseAffineCorrection(text, correction);
  if (!parsed.ok()) return Status::Error(path + ": " + parsed.message());
  return Status::Ok();
}

Status writeAffineCorrection(const std::string& path, const AffineCorrection& correction,
                             const std::string& comment) {
  const Status plausible = checkAffineCorrection(correction, cv::Size());
  if (!plausible.ok()) return plausible;
  std::ostringstream text;
  if (!comment.empty()) {
    std::istringstream lines(comment);
    std::string line;
    while (std::getline(lines, line)) text << (line.empty() ? "#" : "# " + line) << "\n";
  }
  text << "# Affine rectification of the right image: p_rect = scale * R(roll) * (p - centre) + centre + (tx, ty)\n";
  for (const Key& key : kKeys) {
    text << key.name << ": " << formatNumber(correction.*key.field) << "  # " << key.comment << "\n";
  }
  std::ofstream file(path, std::ios::binary | std::ios::trunc);
  if (!file) return Status::Error("affine correction: cannot write '" + path + "'");
  file << text.str();
  file.close();
  if (!file) return Status::Error("affine correction: writing '" + path + "' failed");
  return Status::Ok();
}

}  // namespace embedded_stereo
