// A synthetic rectified stereo scene with exactly known geometry, for tests (ROS-free):
// a textured fronto-parallel background plane at depth plane_depth and a textured box whose
// front face is fronto-parallel at box_depth < plane_depth and which reaches back to the plane.
//
// Geometry (left camera frame, metres; x right, y down, z forward; right camera at x = +T):
//   u_l = fx X / Z + cx_l,   u_r = fx (X - T) / Z + cx_r,   v = fy Y / Z + cy,
// so the pixel disparity is x_l - x_r = fx T / Z + (cx_l - cx_r) and the geometric disparity
// (what stereo_msgs/DisparityImage carries) is fx T / Z. Each image is rendered by casting the
// ray of every pixel centre into the scene and sampling a smooth, world-attached procedural
// texture at the hit point, so both views see the same continuous surface texture and the
// ground-truth disparities are exact, subpixel included.
#pragma once

#include <array>
#include <cstdint>
#include <opencv2/core.hpp>
#include <string>

namespace embedded_stereo {
namespace testing_support {

// A rectified pinhole stereo rig (R = identity, no distortion, equal fx and fy per camera).
struct SyntheticRig {
  int width = 320;          // image columns, pixels
  int height = 240;         // image rows, pixels
  double fx = 400.0;        // focal length, pixels (fx = fy, both cameras)
  double cx_left = 159.5;   // principal point column of the left camera, pixels
  double cx_right = 159.5;  // principal point column of the right camera (!= cx_left: verged)
  double cy = 119.5;        // principal point row, both cameras, pixels
  double baseline = 0.2;    // T, metres; the right camera sits at x = +T
};

// The scene: background plane and box, in the left camera frame (metres).
struct SyntheticSceneGeometry {
  double plane_depth = 4.3;  // Z1, depth of the background plane (fx T / Z1 = 18.6 px)
  double box_depth = 1.9;    // Z2 < Z1, depth of the box's front face (42.1 px)
  double box_x_min = -0.55;  // lateral extent of the box
  double box_x_max = -0.05;
  double box_y_min = -0.30;  // vertical extent of the box (y down)
  double box_y_max = 0.35;
  // Texture feature size as seen in the image, pixels (texel pitch on each surface is
  // texel_pixels * depth / fx), and the seed of the deterministic texture.
  double texel_pixels = 3.0;
  unsigned texture_seed = 20261213u;
};

// What a left-view pixel sees.
enum class SceneSurface : uint8_t {
  kNothing = 0,   // no surface (never happens with the default geometry)
  kPlane = 1,     // the background plane (fronto-parallel)
  kBoxFront = 2,  // the box's front face (fronto-parallel)
  kBoxSide = 3,   // a side, top or bottom face of the box (slanted)
};

// One rendered stereo pair with the ground truth of the left view.
struct SyntheticStereoPair {
  cv::Mat left, right;          // CV_8UC3, RGB channel order (sensor_msgs "rgb8")
  cv::Mat depth;                // CV_32F, Z in metres of each left pixel, NaN where nothing
  cv::Mat pixel_disparity;      // CV_32F, x_l - x_r = fx T / Z + (cx_l - cx_r), NaN as depth
  cv::Mat geometric_disparity;  // CV_32F, fx T / Z (principal-point offset removed)
  cv::Mat surface;              // CV_8U, SceneSurface of each left pixel
  cv::Mat visible_in_right;     // CV_8U, 255 where the left pixel's point is seen by the
                                // right camera (inside its image and not occluded), else 0
};

// Renders the pair. Deterministic: the same rig and geometry give the same images.
SyntheticStereoPair renderSyntheticScene(const SyntheticRig& rig,
                                         const SyntheticSceneGeometry& geometry);

// Left pixels whose ground truth a window matcher with a window_size x window_size window and
// the disparity search [min_disparity, max_disparity] (pixel disparities) can be expected to
// reproduce: on a fronto-parallel surface, every pixel of the window on that same surface and
// visible in the right view, the window inside both images. CV_8U, 255 = evaluated.
cv::Mat evaluationMask(const SyntheticStereoPair& pair, int window_size, int min_disparity,
                       int max_disparity);

// Calibration of one camera of the rig, laid out as in sensor_msgs/CameraInfo (row-major),
// with the "plumb_bob" model and zero distortion.
struct PinholeCalibration {
  int width = 0, height = 0;
  std::array<double, 5> D{};   // distortion, all zero
  std::array<double, 9> K{};   // intrinsic matrix
  std::array<double, 9> R{};   // rectification rotation, identity
  std::array<double, 12> P{};  // projection; right camera: P[3] = -fx * T
};

// Calibration of the left and the right camera of the rig.
PinholeCalibration leftCalibration(const SyntheticRig& rig);
PinholeCalibration rightCalibration(const SyntheticRig& rig);

// The named test scenarios shared by the bag writer and the test nodes:
//   "parallel": cx_l = cx_r;  "verged": cx_r = cx_l - 12.25 (same scene, same depth).
// Returns false for an unknown name.
bool syntheticScenario(const std::string& name, SyntheticRig* rig,
                       SyntheticSceneGeometry* geometry);

}  // namespace testing_support
}  // namespace embedded_stereo
