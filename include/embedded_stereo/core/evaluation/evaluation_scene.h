// A stereo pair with ground truth for evaluation, loaded from a scene folder (scene.yaml as in
// ../shared/data/middlebury/*) or from separate files.
#pragma once

#include <string>

#include <opencv2/core.hpp>

#include "embedded_stereo/core/status.h"

namespace embedded_stereo {

struct EvaluationScene {
  std::string name;
  cv::Mat left, right;          // as stored: CV_8UC1 or CV_8UC3 (BGR)
  cv::Mat ground_truth;         // CV_32FC1 disparity of the left view, pixels, 0 = unknown
  cv::Mat right_ground_truth;   // same for the right view; empty if not published
  // Evaluation masks, CV_8UC1 (255 = evaluated; disc: 255 near a discontinuity, 128 other
  // non-occluded pixel); empty where the scene has none.
  cv::Mat nonocc, all, disc, textureless;
  double gt_scale = 1.0;        // stored value / gt_scale = pixels
  double max_disparity = 0.0;   // pixels, largest ground-truth disparity
};

// Loads `directory`/scene.yaml: keys left, right, gt_left, gt_scale, optional name,
// max_disparity, gt_right and masks {nonocc, all, disc, textureless} (file names relative to
// the folder). Fails with the file or key that is missing or unreadable.
Status loadSceneFolder(const std::string& directory, EvaluationScene* scene);

// Loads a pair and ground truth from files; gt_scale > 0 (stored value / gt_scale = pixels,
// 0 = unknown). The masks stay empty; max_disparity is the ground truth's maximum.
Status loadScenePair(const std::string& left, const std::string& right,
                     const std::string& ground_truth, double gt_scale, EvaluationScene* scene);

// Disparities searched for a scene: 0 .. ceil(1.4 * max_disparity) (Tsukuba: 0..20, the
// thesis's search width of 20). Returns the range (count). The evaluate tool's rule, and the
// quality tests' for their anchors (rounded up to 16 for StereoSGBM).
int sceneDisparityRange(const EvaluationScene& scene);

// The range OpenCV's anchors (StereoBM, StereoSGBM) search for a scene range: rounded up to
// their multiple of 16.
int anchorDisparityRange(int scene_range);

// Grey image (CV_8UC1) of a scene image as the package converts it (grey_image.h): 16-bit
// shifted to 8, BGR or BGRA to grey.
Status sceneGrey(const cv::Mat& image, cv::Mat* grey);

}  // namespace embedded_stereo
