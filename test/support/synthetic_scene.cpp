#include "synthetic_scene.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <opencv2/imgproc.hpp>

namespace embedded_stereo {
namespace testing_support {
namespace {

constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();

// Texture of each face, so neighbouring surfaces never share a pattern.
enum class TextureFace : unsigned { kPlane = 1, kBoxFront = 2, kBoxSideX = 3, kBoxSideY = 4 };

// Where a ray hits the scene: depth Z, surface, and 2-D texture coordinates on the face.
struct RayHit {
  double z = 0;
  SceneSurface surface = SceneSurface::kNothing;
  TextureFace face = TextureFace::kPlane;
  double s = 0, t = 0;  // metres along the face
  double x = 0, y = 0;  // the point in the left camera frame
};

// Integer hash to [0, 1) of a lattice point (deterministic, platform independent).
double latticeValue(int64_t ix, int64_t iy, unsigned seed) {
  uint64_t h = static_cast<uint64_t>(ix) * 0x9E3779B97F4A7C15ull ^
               static_cast<uint64_t>(iy) * 0xC2B2AE3D27D4EB4Full ^
               (static_cast<uint64_t>(seed) << 32);
  h ^= h >> 33;
  h *= 0xFF51AFD7ED558CCDull;
  h ^= h >> 33;
  h *= 0xC4CEB9FE1A85EC53ull;
  h ^= h >> 33;
  return static_cast<double>(h >> 11) * (1.0 / 9007199254740992.0);
}

// Smooth value noise in [0, 1]: lattice values with pitch `pitch`, C1 (smoothstep)
// interpolation, so point samples of it are a band-limited-enough texture for matching.
double valueNoise(double s, double t, double pitch, unsigned seed) {
  const double fs = s / pitch, ft = t / pitch;
  const double s0 = std::floor(fs), t0 = std::floor(ft);
  const double a = fs - s0, b = ft - t0;
  const double wa = a * a * (3 - 2 * a), wb = b * b * (3 - 2 * b);
  const auto is = static_cast<int64_t>(s0), it = static_cast<int64_t>(t0);
  const double v00 = latticeValue(is, it, seed), v10 = latticeValue(is + 1, it, seed);
  const double v01 = latticeValue(is, it + 1, seed), v11 = latticeValue(is + 1, it + 1, seed);
  return (v00 * (1 - wa) + v10 * wa) * (1 - wb) + (v01 * (1 - wa) + v11 * wa) * wb;
}

class SceneRenderer {
 public:
  SceneRenderer(const SyntheticRig& rig, const SyntheticSceneGeometry& g) : rig_(rig), g_(g) {}

  // Casts the ray of pixel (u, v) of the camera centred at x = camera_x with principal point
  // column cx. Returns false if it hits nothing.
  bool cast(double camera_x, double cx, double u, double v, RayHit* hit) const {
    const double dx = (u - cx) / rig_.fx, dy = (v - rig_.cy) / rig_.fx;
    // Box: slab intersection, Z in [box_depth, plane_depth] (the ray's parameter is Z).
    double enter = g_.box_depth, exit = g_.plane_depth;
    SceneSurface surface = SceneSurface::kBoxFront;
    TextureFace face = TextureFace::kBoxFront;
    bool box = slab(camera_x, dx, g_.box_x_min, g_.box_x_max, TextureFace::kBoxSideX, &enter, &exit,
                    &surface, &face) &&
               slab(0.0, dy, g_.box_y_min, g_.box_y_max, TextureFace::kBoxSideY, &enter, &exit,
                    &surface, &face) &&
               enter <= exit && enter < g_.plane_depth;
    if (!box) {
      surface = SceneSurface::kPlane;
      face = TextureFace::kPlane;
      enter = g_.plane_depth;
    }
    hit->z = enter;
    hit->x = camera_x + enter * dx;
    hit->y = enter * dy;
    hit->surface = surface;
    hit->face = face;
    switch (face) {
      case TextureFace::kBoxSideX:
        hit->s = hit->z;
        hit->t = hit->y;
        break;
      case TextureFace::kBoxSideY:
        hit->s = hit->x;
        hit->t = hit->z;
        break;
      default:
        hit->s = hit->x;
        hit->t = hit->y;
        break;
    }
    return true;
  }

  // RGB colour of a hit point, grey levels.
  cv::Vec3b shade(const RayHit& hit) const {
    const double ref_depth = hit.face == TextureFace::kPlane ? g_.plane_depth : g_.box_depth;
    const double pitch = g_.texel_pixels * ref_depth / rig_.fx;
    const unsigned seed = g_.texture_seed * 7u + static_cast<unsigned>(hit.face);
    const double fine = valueNoise(hit.s, hit.t, pitch, seed);
    const double coarse = valueNoise(hit.s, hit.t, 5 * pitch, seed + 101u);
    const double grey = 20.0 + 215.0 * (0.7 * fine + 0.3 * coarse);
    static const double kTint[5][3] = {
        {1, 1, 1}, {1.0, 0.92, 0.80}, {0.80, 0.92, 1.0}, {0.9, 1.0, 0.85}, {1.0, 0.85, 0.95}};
    const double* tint = kTint[static_cast<unsigned>(hit.face)];
    return cv::Vec3b(cv::saturate_cast<uchar>(grey * tint[0]),
                     cv::saturate_cast<uchar>(grey * tint[1]),
                     cv::saturate_cast<uchar>(grey * tint[2]));
  }

 private:
  // Clips the ray parameter range [enter, exit] to origin + Z * dir in [lo, hi]; when the
  // entry moves, the ray enters through a side face. Returns false if the ray misses the slab.
  static bool slab(double origin, double dir, double lo, double hi, TextureFace side, double* enter,
                   double* exit, SceneSurface* surface, TextureFace* face) {
    if (dir == 0.0) return origin >= lo && origin <= hi;
    double t0 = (lo - origin) / dir, t1 = (hi - origin) / dir;
    if (t0 > t1) std::swap(t0, t1);
    if (t0 > *enter) {
      *enter = t0;
      *surface = SceneSurface::kBoxSide;
      *face = side;
    }
    *exit = std::min(*exit, t1);
    return true;
  }

  SyntheticRig rig_;
  SyntheticSceneGeometry g_;
};

PinholeCalibration calibration(const SyntheticRig& rig, double cx, double tx) {
  PinholeCalibration c;
  c.width = rig.width;
  c.height = rig.height;
  c.K = {rig.fx, 0, cx, 0, rig.fx, rig.cy, 0, 0, 1};
  c.R = {1, 0, 0, 0, 1, 0, 0, 0, 1};
  c.P = {rig.fx, 0, cx, tx, 0, rig.fx, rig.cy, 0, 0, 0, 1, 0};
  return c;
}

}  // namespace

SyntheticStereoPair renderSyntheticScene(const SyntheticRig& rig,
                                         const SyntheticSceneGeometry& geometry) {
  const SceneRenderer renderer(rig, geometry);
  SyntheticStereoPair pair;
  pair.left.create(rig.height, rig.width, CV_8UC3);
  pair.right.create(rig.height, rig.width, CV_8UC3);
  pair.depth.create(rig.height, rig.width, CV_32F);
  pair.pixel_disparity.create(rig.height, rig.width, CV_32F);
  pair.geometric_disparity.create(rig.height, rig.width, CV_32F);
  pair.surface.create(rig.height, rig.width, CV_8U);
  pair.visible_in_right.create(rig.height, rig.width, CV_8U);
  const double fT = rig.fx * rig.baseline;
  for (int v = 0; v < rig.height; ++v) {
    for (int u = 0; u < rig.width; ++u) {
      RayHit right_hit;
      renderer.cast(rig.baseline, rig.cx_right, u, v, &right_hit);
      pair.right.at<cv::Vec3b>(v, u) = renderer.shade(right_hit);

      RayHit hit;
      renderer.cast(0.0, rig.cx_left, u, v, &hit);
      pair.left.at<cv::Vec3b>(v, u) = renderer.shade(hit);
      pair.surface.at<uchar>(v, u) = static_cast<uchar>(hit.surface);
      if (hit.surface == SceneSurface::kNothing) {
        pair.depth.at<float>(v, u) = kNaN;
        pair.pixel_disparity.at<float>(v, u) = kNaN;
        pair.geometric_disparity.at<float>(v, u) = kNaN;
        pair.visible_in_right.at<uchar>(v, u) = 0;
        continue;
      }
      pair.depth.at<float>(v, u) = static_cast<float>(hit.z);
      pair.geometric_disparity.at<float>(v, u) = static_cast<float>(fT / hit.z);
      pair.pixel_disparity.at<float>(v, u) =
          static_cast<float>(fT / hit.z + (rig.cx_left - rig.cx_right));
      // Seen by the right camera: inside its image, and its ray through the projection hits
      // this same point first.
      const double u_r = rig.fx * (hit.x - rig.baseline) / hit.z + rig.cx_right;
      bool visible = u_r >= -0.5 && u_r <= rig.width - 0.5;
      if (visible) {
        RayHit back;
        renderer.cast(rig.baseline, rig.cx_right, u_r, v, &back);
        visible = std::abs(back.z - hit.z) <= 1e-9 * hit.z + 1e-12;
      }
      pair.visible_in_right.at<uchar>(v, u) = visible ? 255 : 0;
    }
  }
  return pair;
}

cv::Mat evaluationMask(const SyntheticStereoPair& pair, int window_size, int min_disparity,
                       int max_disparity) {
  const int radius = window_size / 2;
  const cv::Mat kernel = cv::Mat::ones(window_size, window_size, CV_8U);
  cv::Mat mask = cv::Mat::zeros(pair.surface.size(), CV_8U);
  for (SceneSurface s : {SceneSurface::kPlane, SceneSurface::kBoxFront}) {
    cv::Mat on_surface = (pair.surface == static_cast<uchar>(s)) & pair.visible_in_right;
    cv::Mat whole_window;
    cv::erode(on_surface, whole_window, kernel, cv::Point(-1, -1), 1, cv::BORDER_CONSTANT,
              cv::Scalar(0));
    mask |= whole_window;
  }
  const int cols = mask.cols;
  for (int v = 0; v < mask.rows; ++v) {
    for (int u = 0; u < cols; ++u) {
      if (!mask.at<uchar>(v, u)) continue;
      const float d = pair.pixel_disparity.at<float>(v, u);
      const bool in_range = d >= min_disparity + 1 && d <= max_disparity - 1;
      const double x_r_lo = u - std::ceil(d) - radius, x_r_hi = u - std::floor(d) + radius;
      const bool right_inside = x_r_lo >= 0 && x_r_hi <= cols - 1;
      if (!in_range || !right_inside) mask.at<uchar>(v, u) = 0;
    }
  }
  return mask;
}

PinholeCalibration leftCalibration(const SyntheticRig& rig) {
  return calibration(rig, rig.cx_left, 0.0);
}

PinholeCalibration rightCalibration(const SyntheticRig& rig) {
  return calibration(rig, rig.cx_right, -rig.fx * rig.baseline);
}

bool syntheticScenario(const std::string& name, SyntheticRig* rig,
                       SyntheticSceneGeometry* geometry) {
  *rig = SyntheticRig();
  *geometry = SyntheticSceneGeometry();
  if (name == "parallel") return true;
  if (name == "verged") {
    rig->cx_right = rig->cx_left - 12.25;
    return true;
  }
  return false;
}

}  // namespace testing_support
}  // namespace embedded_stereo
