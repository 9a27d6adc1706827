#include "embedded_stereo/core/evaluation/evaluation_scene.h"

#include <cmath>
#include <fstream>

#include <opencv2/imgcodecs.hpp>
#include <yaml-cpp/yaml.h>

#include "embedded_stereo/core/grey_image.h"

namespace embedded_stereo {
namespace {

bool fileExists(const std::string& path) { return std::ifstream(path).good(); }

Status readImage(const std::string& path, int flags, const char* what, cv::Mat* out) {
  if (!fileExists(path)) return Status::Error(std::string(what) + " file not found: " + path);
  *out = cv::imread(path, flags);
  if (out->empty()) return Status::Error(std::string("cannot read ") + what + " image " + path);
  return Status::Ok();
}

Status readGroundTruth(const std::string& path, double scale, cv::Mat* gt) {
  cv::Mat raw;
  Status s = readImage(path, cv::IMREAD_ANYDEPTH | cv::IMREAD_GRAYSCALE, "ground truth", &raw);
  if (!s.ok()) return s;
  raw.convertTo(*gt, CV_32F, 1.0 / scale);
  return Status::Ok();
}

// Left, right and ground truth are colour/grey 8-bit; the pair must have the same size.
Status finish(EvaluationScene* scene) {
  if (scene->left.size() != scene->right.size()) {
    return Status::Error("left and right images of scene '" + scene->name +
                         "' differ in size");
  }
  if (scene->ground_truth.size() != scene->left.size()) {
    return Status::Error("ground truth of scene '" + scene->name +
                         "' does not have the size of the left image");
  }
  if (scene->max_disparity <= 0.0) cv::minMaxLoc(scene->ground_truth, nullptr, &scene->max_disparity);
  return Status::Ok();
}

}  // namespace

Status loadSceneFolder(const std::string& directory, EvaluationScene* scene) {
  const std::string yaml_path = directory + "/scene.yaml";
  if (!fileExists(yaml_path)) return Status::Error("no scene.yaml in " + directory);
  YAML::Node yaml;
  try {
    yaml = YAML::LoadFile(yaml_path);
  } catch (const std::exception& e) {
    return Status::Error("cannot parse " + yaml_path + ": " + e.what());
  }
  EvaluationScene s;
  try {
    for (const char* key : {"left", "right", "gt_left", "gt_scale"}) {
      if (!yaml[key]) return Status::Error(yaml_path + " lacks the key '" + key + "'");
    }
    std::string name = directory;
    while (!name.empty() && name.back() == '/') name.pop_back();
    s.name = yaml["name"] ? yaml["name"].as<std::string>() : name.substr(name.find_last_of('/') + 1);
    s.gt_scale = yaml["gt_scale"].as<double>();
    if (!(s.gt_scale > 0.0)) return Status::Error(yaml_path + ": gt_scale must be > 0");
    if (yaml["max_disparity"]) s.max_disparity = yaml["max_disparity"].as<double>();
    const auto path = [&](const YAML::Node& n) { return directory + "/" + n.as<std::string>(); };
    Status st = readImage(path(yaml["left"]), cv::IMREAD_UNCHANGED, "left", &s.left);
    if (st.ok()) st = readImage(path(yaml["right"]), cv::IMREAD_UNCHANGED, "right", &s.right);
    if (st.ok()) st = readGroundTruth(path(yaml["gt_left"]), s.gt_scale, &s.ground_truth);
    if (st.ok() && yaml["gt_right"]) {
      st = readGroundTruth(path(yaml["gt_right"]), s.gt_scale, &s.right_ground_truth);
    }
    if (!st.ok()) return st;
    if (const YAML::Node masks = yaml["masks"]) {
      const std::pair<const char*, cv::Mat*> mask_keys[] = {
          {"nonocc", &s.nonocc}, {"all", &s.all}, {"disc", &s.disc}, {"textureless", &s.textureless}};
      for (const auto& [key, mat] : mask_keys) {
        if (!masks[key]) continue;
        st = readImage(path(masks[key]), cv::IMREAD_GRAYSCALE, key, mat);
        if (!st.ok()) return st;
        if (mat->size() != s.left.size()) {
          return Status::Error(std::string("mask '") + key + "' of " + yaml_path +
                               " does not have the image size");
        }
      }
    }
  } catch (const YAML::Exception& e) {
    return Status::Error("bad value in " + yaml_path + ": " + e.what());
  }
  const Status st = finish(&s);
  if (!st.ok()) return st;
  *scene = std::move(s);
  return Status::Ok();
}

Status loadScenePair(const std::string& left, const std::string& right,
                     const std::string& ground_truth, double gt_scale, EvaluationScene* scene) {
  if (!(gt_scale > 0.0)) return Status::Error("--gt-scale must be > 0");
  EvaluationScene s;
  std::string name = left.substr(left.find_last_of('/') + 1);
  s.name = name.substr(0, name.find_last_of('.'));
  s.gt_scale = gt_scale;
  Status st = readImage(left, cv::IMREAD_UNCHANGED, "left", &s.left);
  if (st.ok()) st = readImage(right, cv::IMREAD_UNCHANGED, "right", &s.right);
  if (st.ok()) st = readGroundTruth(ground_truth, gt_scale, &s.ground_truth);
  if (st.ok()) st = finish(&s);
  if (!st.ok()) return st;
  *scene = std::move(s);
  return Status::Ok();
}

int sceneDisparityRange(const EvaluationScene& scene) {
  return static_cast<int>(std::ceil(1.4 * scene.max_disparity - 1e-9)) + 1;
}

int anchorDisparityRange(int scene_range) { return (scene_range + 15) / 16 * 16; }

Status sceneGrey(const cv::Mat& image, cv::Mat* grey) {
  cv::Mat eight_bit = image;
  if (image.depth() == CV_16U) image.convertTo(eight_bit, CV_8U, 1.0 / 256.0);
  switch (eight_bit.channels()) {
    case 1: return toGrey(eight_bit, PixelEncoding::kMono8, grey, grey);
    case 3: return toGrey(eight_bit, PixelEncoding::kBgr8, grey, grey);
    case 4: return toGrey(eight_bit, PixelEncoding::kBgra8, grey, grey);
    default: return Status::Error("scene image has an unsupported channel count");
  }
}

}  // namespace embedded_stereo
