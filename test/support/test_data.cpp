#include "test_data.h"

#include <cstdlib>
#include <fstream>

#include <opencv2/imgcodecs.hpp>

namespace embedded_stereo {
namespace testing_support {
namespace {

bool exists(const std::string& path) { return std::ifstream(path).good(); }


// Reads "key: value" from a flat scene.yaml (only the top-level scalars we need).
std::string yamlValue(const std::string& file, const std::string& key) {
  std::ifstream in(file);
  std::string line;
  while (std::getline(in, line)) {
    if (line.rfind(key + ":", 0) == 0) {
      std::string v = line.substr(key.size() + 1);
      const auto hash = v.find('#');
      if (hash != std::string::npos) v = v.substr(0, hash);
      const auto b = v.find_first_not_of(" \t");
      const auto e = v.find_last_not_of(" \t\r");
      return b == std::string::npos ? "" : v.substr(b, e - b + 1);
    }
  }
  return "";
}

}  // namespace

std::string sharedDataDir() {
  if (const char* env = std::getenv("EMBEDDED_STEREO_SHARED_DATA")) {
    if (exists(std::string(env) + "/middlebury/README.md")) return env;
  }
#ifdef EMBEDDED_STEREO_SHARED_DATA
  if (exists(std::string(EMBEDDED_STEREO_SHARED_DATA) + "/middlebury/README.md"))
    return EMBEDDED_STEREO_SHARED_DATA;
#endif
  return "";
}

std::string sourceDir() {
#ifdef EMBEDDED_STEREO_SOURCE_DIR
  return EMBEDDED_STEREO_SOURCE_DIR;
#else
  return ".";
#endif
}

std::string opencvDocDataDir() {
  const std::string dir = "/usr/share/doc/opencv-doc/examples/data";
  return exists(dir + "/aloeL.jpg") ? dir : "";
}

std::vector<std::string> middleburyScenes() {
  std::vector<std::string> names;
  const std::string root = sharedDataDir();
  if (root.empty()) return names;
  for (const char* n : {"tsukuba", "venus", "teddy", "cones"}) {
    if (exists(root + "/middlebury/" + n + "/scene.yaml")) names.push_back(n);
  }
  return names;
}

bool loadMiddleburyScene(const std::string& name, GroundTruthScene* scene) {
  const std::string root = sharedDataDir();
  if (root.empty()) return false;
  const std::string dir = root + "/middlebury/" + name;
  const std::string yaml = dir + "/scene.yaml";
  if (!exists(yaml)) return false;
  scene->name = name;
  scene->left = cv::imread(dir + "/" + yamlValue(yaml, "left"), cv::IMREAD_COLOR);
  scene->right = cv::imread(dir + "/" + yamlValue(yaml, "right"), cv::IMREAD_COLOR);
  const cv::Mat gt_raw = cv::imread(dir + "/" + yamlValue(yaml, "gt_left"), cv::IMREAD_GRAYSCALE);
  const double scale = std::atof(yamlValue(yaml, "gt_scale").c_str());
  scene->max_disparity = std::atof(yamlValue(yaml, "max_disparity").c_str());
  if (scene->left.empty() || scene->right.empty() || gt_raw.empty() || scale <= 0) return false;
  gt_raw.convertTo(scene->gt, CV_32F, 1.0 / scale);
  scene->nonocc = cv::imread(dir + "/nonocc.png", cv::IMREAD_GRAYSCALE);
  scene->all = cv::imread(dir + "/all.png", cv::IMREAD_GRAYSCALE);
  scene->disc = cv::imread(dir + "/disc.png", cv::IMREAD_GRAYSCALE);
  return !scene->nonocc.empty();
}

bool loadAloeScene(GroundTruthScene* scene) {
  const std::string dir = opencvDocDataDir();
  if (dir.empty()) return false;
  scene->name = "aloe";
  scene->left = cv::imread(dir + "/aloeL.jpg", cv::IMREAD_COLOR);
  scene->right = cv::imread(dir + "/aloeR.jpg", cv::IMREAD_COLOR);
  const cv::Mat gt_raw = cv::imread(dir + "/aloeGT.png", cv::IMREAD_GRAYSCALE);
  if (scene->left.empty() || scene->right.empty() || gt_raw.empty()) return false;
  gt_raw.convertTo(scene->gt, CV_32F);
  scene->nonocc = (gt_raw > 0);
  scene->all = scene->nonocc.clone();
  scene->disc = cv::Mat();
  double mx = 0;
  cv::minMaxLoc(scene->gt, nullptr, &mx);
  scene->max_disparity = mx;
  return true;
}

cv::Mat randomImage(int rows, int cols, int type, unsigned seed, int stride_pad) {
  cv::Mat buffer(rows, cols + stride_pad, type);
  cv::RNG rng(seed);
  const double hi = CV_MAT_DEPTH(type) == CV_16U ? 65536.0 : 256.0;
  rng.fill(buffer, cv::RNG::UNIFORM, 0.0, hi);
  return buffer(cv::Rect(0, 0, cols, rows));
}

}  // namespace testing_support
}  // namespace embedded_stereo
