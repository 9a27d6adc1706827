#include "camera_feed.h"

#include <cmath>
#include <cstdlib>

#include <glob.h>

#include <opencv2/imgcodecs.hpp>

namespace embedded_stereo {
namespace fpga {
namespace {

bool startsWith(const std::string& s, const std::string& prefix) { return s.rfind(prefix, 0) == 0; }

// The number after "name:" in `spec`; false if it is not one.
bool numberOf(const std::string& spec, size_t at, double* value) {
  const char* text = spec.c_str() + at;
  char* end = nullptr;
  *value = std::strtod(text, &end);
  return end != text && *end == '\0' && std::isfinite(*value);
}

Status readFiles(const std::string& pattern, const char* view, std::vector<cv::Mat>* frames) {
  glob_t found{};
  const int rc = ::glob(pattern.c_str(), 0, nullptr, &found);
  std::vector<std::string> paths(found.gl_pathv, found.gl_pathv + (rc == 0 ? found.gl_pathc : 0));
  ::globfree(&found);
  if (paths.empty()) return Status::Error(std::string("camera-") + view + " '" + pattern + "' matches no file");
  frames->clear();
  for (const std::string& path : paths) {  // glob() sorts by name
    cv::Mat image = cv::imread(path, cv::IMREAD_GRAYSCALE);
    if (image.empty()) return Status::Error(std::string("camera-") + view + ": cannot read " + path + " as an image");
    frames->push_back(image);
  }
  return Status::Ok();
}

// A blocky texture: 4x4 blocks of pseudo-random grey levels.
inline uint8_t texture(int64_t x, int64_t y) {
  const uint64_t bx = static_cast<uint64_t>(x >> 2), by = static_cast<uint64_t>(y >> 2);
  uint64_t h = bx * 0x9E3779B97F4A7C15ull ^ (by + 0x632BE59BD9B4E019ull) * 0xC2B2AE3D27D4EB4Full;
  h ^= h >> 29;
  h *= 0xBF58476D1CE4E5B9ull;
  return static_cast<uint8_t>(h >> 56);
}

}  // namespace

bool CameraFeedSettings::isCameraSpec(const std::string& spec) {
  return startsWith(spec, "camera-left:") || startsWith(spec, "camera-right:") ||
         startsWith(spec, "camera-rate:") || startsWith(spec, "camera-skew-us:") || startsWith(spec, "cameras:");
}

Status CameraFeedSettings::add(const std::string& spec) {
  double value = 0;
  if (startsWith(spec, "camera-left:")) {
    left_glob = spec.substr(12);
  } else if (startsWith(spec, "camera-right:")) {
    right_glob = spec.substr(13);
  } else if (startsWith(spec, "camera-rate:")) {
    if (!numberOf(spec, 12, &value)) return Status::Error("'" + spec + "': camera-rate takes frames per second");
    rate_hz = value;
  } else if (startsWith(spec, "camera-skew-us:")) {
    if (!numberOf(spec, 15, &value)) return Status::Error("'" + spec + "': camera-skew-us takes microseconds");
    skew_s = value * 1e-6;
  } else if (spec == "cameras:none") {
    present = false;
  } else {
    return Status::Error("'" + spec + "': use camera-left:GLOB, camera-right:GLOB, camera-rate:HZ, "
                         "camera-skew-us:US or cameras:none");
  }
  return Status::Ok();  // ranges and pairing: check(), once all are given
}

Status CameraFeedSettings::check() const {
  if (!(rate_hz >= 1.0 && rate_hz <= 50.0)) {
    return Status::Error("camera rate " + std::to_string(rate_hz) + " Hz: the cameras run at 1..50 frames per second");
  }
  if (!(std::fabs(skew_s) < 1.0 / (3.0 * rate_hz))) {
    return Status::Error("camera skew " + std::to_string(skew_s * 1e6) + " us: must stay under a third of the frame period (" +
                         std::to_string(1e6 / (3.0 * rate_hz)) + " us), or pairs could not be told apart");
  }
  if (left_glob.empty() != right_glob.empty()) {
    return Status::Error("camera files: give both camera-left and camera-right, or neither (the test pattern)");
  }
  return Status::Ok();
}

Status CameraFeed::load(const CameraFeedSettings& settings) {
  Status s = settings.check();
  if (!s.ok()) return s;
  settings_ = settings;
  left_.clear();
  right_.clear();
  if (settings.left_glob.empty()) return Status::Ok();
  std::vector<cv::Mat> left, right;
  if (!(s = readFiles(settings.left_glob, "left", &left)).ok()) return s;
  if (!(s = readFiles(settings.right_glob, "right", &right)).ok()) return s;
  if (left.size() != right.size()) {
    return Status::Error("camera files: " + std::to_string(left.size()) + " left and " + std::to_string(right.size()) +
                         " right images; a frame needs one of each");
  }
  for (size_t i = 0; i < left.size(); ++i) {
    if (left[i].size() != left[0].size() || right[i].size() != left[0].size()) {
      return Status::Error("camera files: frame " + std::to_string(i) + " differs in size from frame 0 (a camera's frames all have one size)");
    }
  }
  left_ = std::move(left);
  right_ = std::move(right);
  return Status::Ok();
}

const cv::Mat& CameraFeed::frame(int view, uint64_t frame, int width, int height) {
  if (!left_.empty()) return (view == 0 ? left_ : right_)[frame % left_.size()];
  renderTestPattern(view, frame, width, height, &pattern_[view]);
  return pattern_[view];
}

void renderTestPattern(int view, uint64_t frame, int width, int height, cv::Mat* out) {
  out->create(height, width, CV_8UC1);
  // left(x) = texture(x + 2 frame), right(x) = left(x + d): a match at disparity d.
  const int64_t shift = 2 * static_cast<int64_t>(frame % (1u << 20)) + (view == 1 ? kTestPatternDisparity : 0);
  for (int y = 0; y < height; ++y) {
    uint8_t* row = out->ptr<uint8_t>(y);
    for (int x = 0; x < width; ++x) row[x] = texture(x + shift, y);
  }
}

}  // namespace fpga
}  // namespace embedded_stereo
