// Test data shared by the tests: where ../shared/data is, Middlebury scenes, synthetic scenes.
#pragma once

#include <string>
#include <vector>

#include <opencv2/core.hpp>

namespace embedded_stereo {
namespace testing_support {

// ../shared/data beside the repository (or $EMBEDDED_STEREO_SHARED_DATA); empty if absent.
std::string sharedDataDir();
// Root of the repository sources.
std::string sourceDir();
// Directory of Debian's opencv-doc example data (Aloe, chessboards); empty if absent.
std::string opencvDocDataDir();

// A stereo scene with ground truth of the left view.
struct GroundTruthScene {
  std::string name;
  cv::Mat left, right;   // as stored (colour or grey, 8-bit)
  cv::Mat gt;            // CV_32F disparity in pixels, 0 = unknown
  cv::Mat nonocc, all, disc;  // CV_8U masks (255 = evaluated; disc as in the Middlebury README)
  double max_disparity = 0;   // pixels
};

// Names of the scenes in ../shared/data/middlebury (empty if absent).
std::vector<std::string> middleburyScenes();
// Loads a Middlebury scene by name; false if missing.
bool loadMiddleburyScene(const std::string& name, GroundTruthScene* scene);
// Loads Debian's Aloe pair (gt in pixels, nonocc = known gt); false if missing.
bool loadAloeScene(GroundTruthScene* scene);

// Random 8-bit image (uniform noise, seeded) of the given size; `stride_pad` extra columns in
// the underlying buffer so that step != width.
cv::Mat randomImage(int rows, int cols, int type, unsigned seed, int stride_pad = 0);

}  // namespace testing_support
}  // namespace embedded_stereo
