#include "embedded_stereo/ros/stereo_geometry.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <vector>

#include <opencv2/calib3d.hpp>

namespace embedded_stereo {
namespace {

std::string sizeText(int width, int height) {
  return std::to_string(width) + "x" + std::to_string(height);
}

template <typename Array>
bool allZero(const Array& values) {
  return std::all_of(values.begin(), values.end(), [](double v) { return v == 0.0; });
}

// "P[2] = inf, P[6] = nan" for the entries of `values` that are not finite; "" if all are.
template <typename Array>
std::string nonFiniteEntries(const Array& values, const std::string& name) {
  std::ostringstream s;
  for (size_t i = 0; i < values.size(); ++i) {
    if (std::isfinite(values[i])) continue;
    s << (s.tellp() > 0 ? ", " : "") << name << "[" << i << "] = " << values[i];
  }
  return s.str();
}

template <typename Array>
Status checkFinite(const Array& values, const std::string& name, const std::string& what) {
  const std::string bad = nonFiniteEntries(values, name);
  if (bad.empty()) return Status::Ok();
  return Status::Error(what + " has " + bad + ": " + name + " must be finite (corrupt calibration?)");
}

// A pinhole matrix laid out as K (3x3, stride 3) or the left 3x3 of P (stride 4): positive
// focal lengths of plausible size and aspect, principal point near the image, no skew, last
// row [0 0 1].
Status checkPinhole(const double* m, int stride, const std::string& name, const cv::Size& size,
                    const std::string& what) {
  const double fx = m[0], fy = m[stride + 1], cx = m[2], cy = m[stride + 2];
  std::ostringstream s;
  s << what << " ";
  const double longest = std::max(size.width, size.height);
  if (!(fx > 0.0) || !(fy > 0.0)) {
    s << "has invalid focal lengths " << name << "[0] = " << fx << ", " << name << "["
      << stride + 1 << "] = " << fy << " (must be positive)";
  } else if (fx > 1000.0 * longest || fy > 1000.0 * longest) {
    s << "has implausible focal lengths " << name << "[0] = " << fx << ", " << name << "["
      << stride + 1 << "] = " << fy << " (over 1000 image widths)";
  } else if (fx > 5.0 * fy || fy > 5.0 * fx) {
    s << "has implausible focal lengths " << name << "[0] = " << fx << ", " << name << "["
      << stride + 1 << "] = " << fy << " (aspect beyond 1:5)";
  } else if (cx < -size.width || cx > 2.0 * size.width || cy < -size.height ||
             cy > 2.0 * size.height) {
    s << "has an implausible principal point " << name << "[2] = " << cx << ", " << name << "["
      << stride + 2 << "] = " << cy << " (more than an image size outside the "
      << sizeText(size.width, size.height) << " image)";
  } else if (std::fabs(m[1]) > 0.01 * fx) {
    s << "has skew " << name << "[1] = " << m[1] << ", which is not supported";
  } else if (m[stride] != 0.0) {
    s << "has " << name << "[" << stride << "] = " << m[stride] << ", not 0";
  } else if (m[2 * stride] != 0.0 || m[2 * stride + 1] != 0.0 || m[2 * stride + 2] != 1.0) {
    s << "has a last row " << name << "[" << 2 * stride << ".." << 2 * stride + 2 << "] = "
      << m[2 * stride] << " " << m[2 * stride + 1] << " " << m[2 * stride + 2]
      << ", not 0 0 1";
  } else {
    return Status::Ok();
  }
  return Status::Error(s.str());
}

// Whether a rectification mapping is sane: the middle of the rectified image must show the
// middle of the raw image. A 9x9 grid over the central half of the rectified image (in each
// direction) is mapped to raw pixels as cv::initUndistortRectifyMap does (through P, R^T, D,
// K); every point must land inside the raw image, in order along rows and columns (no fold).
// The outer parts are not checked: there, the distortion polynomial of a real lens may fold
// back (the corners of an alpha = 1 rectification of a strongly distorted lens do).
Status checkRectificationMapping(const sensor_msgs::CameraInfo& info, const std::string& what) {
  const int n = 9;
  const cv::Matx33d R_inverse = cv::Matx33d(info.R.data()).t();
  std::vector<cv::Point3d> rays;
  rays.reserve(n * n);
  for (int j = 0; j < n; ++j) {
    for (int i = 0; i < n; ++i) {
      const double u = (info.width - 1) * (0.25 + 0.5 * i / (n - 1));
      const double v = (info.height - 1) * (0.25 + 0.5 * j / (n - 1));
      const cv::Vec3d ray = R_inverse * cv::Vec3d((u - info.P[2]) / info.P[0], (v - info.P[6]) / info.P[5], 1.0);
      if (!(ray[2] > 0.0)) {
        return Status::Error(what + ": R turns the middle of the rectified image behind the "
                             "camera (implausible rectification matrix)");
      }
      rays.emplace_back(ray[0] / ray[2], ray[1] / ray[2], 1.0);
    }
  }
  std::vector<cv::Point2d> raw;
  const cv::Matx33d K(info.K.data());
  try {
    if (info.distortion_model == "equidistant") {
      std::vector<cv::Point3d> points(rays.begin(), rays.end());
      cv::fisheye::projectPoints(points, raw, cv::Vec3d(), cv::Vec3d(), K, info.D);
    } else {
      cv::projectPoints(rays, cv::Vec3d(), cv::Vec3d(), K, info.D, raw);
    }
  } catch (const cv::Exception& e) {
    return Status::Error(what + ": distortion model '" + info.distortion_model + "' with " +
                         std::to_string(info.D.size()) + " coefficients cannot be applied: " +
                         e.what());
  }
  auto inside = [&](const cv::Point2d& p) {
    return std::isfinite(p.x) && std::isfinite(p.y) && p.x >= -0.5 && p.y >= -0.5 &&
           p.x <= info.width - 0.5 && p.y <= info.height - 0.5;
  };
  int inside_count = 0;
  bool ordered = true;
  for (int j = 0; j < n; ++j) {
    for (int i = 0; i < n; ++i) {
      const cv::Point2d& p = raw[j * n + i];
      inside_count += inside(p);
      if (i > 0 && !(p.x > raw[j * n + i - 1].x)) ordered = false;
      if (j > 0 && !(p.y > raw[(j - 1) * n + i].y)) ordered = false;
    }
  }
  if (ordered && inside_count == n * n) return Status::Ok();
  std::ostringstream s;
  s << what << ": the calibration maps the rectified image implausibly ("
    << (ordered ? "" : "folded; ") << inside_count << " of " << n * n
    << " points of the middle inside the raw image): check the distortion coefficients D = [";
  for (size_t i = 0; i < info.D.size(); ++i) s << (i ? ", " : "") << info.D[i];
  s << "] (" << info.distortion_model << ") and K, R, P";
  return Status::Error(s.str());
}

}  // namespace

Status checkCameraInfo(const sensor_msgs::CameraInfo& info, const cv::Size& image_size,
                       const std::string& side) {
  const std::string what = side + " camera_info";
  if (info.width == 0 || info.height == 0) {
    return Status::Error(what + " has no image size (width/height 0): missing calibration?");
  }
  if (static_cast<int>(info.width) != image_size.width ||
      static_cast<int>(info.height) != image_size.height) {
    return Status::Error(what + " is for " + sizeText(info.width, info.height) +
                         " images but the " + side + " image is " +
                         sizeText(image_size.width, image_size.height));
  }
  if (info.binning_x > 1 || info.binning_y > 1 || info.roi.width != 0 || info.roi.height != 0) {
    return Status::Error(what + " uses binning or a region of interest, which is not supported");
  }
  Status status = checkFinite(info.P, "P", what);
  if (!status) return status;
  if (allZero(info.P)) {
    return Status::Error(what + " has an all-zero projection matrix P: camera not calibrated");
  }
  status = checkPinhole(info.P.data(), 4, "P", image_size, what);
  if (!status) return status;
  if (info.P[11] != 0.0) {
    return Status::Error(what + " has P[11] = " + std::to_string(info.P[11]) +
                         ", not 0 (not a rectified projection)");
  }
  return Status::Ok();
}

Status checkRectificationCalibration(const sensor_msgs::CameraInfo& info,
                                     const cv::Size& image_size, const std::string& side) {
  Status status = checkCameraInfo(info, image_size, side);
  if (!status) return status;
  const std::string what = side + " camera_info";
  for (const Status& s : {checkFinite(info.K, "K", what), checkFinite(info.D, "D", what),
                          checkFinite(info.R, "R", what)}) {
    if (!s) return s;
  }
  if (allZero(info.K)) {
    return Status::Error(what + " has an all-zero camera matrix K: camera not calibrated");
  }
  status = checkPinhole(info.K.data(), 3, "K", image_size, what);
  if (!status) return status;
  const cv::Matx33d R(info.R.data());
  const double off_identity = cv::norm(R * R.t() - cv::Matx33d::eye(), cv::NORM_INF);
  if (off_identity > 1e-3 || cv::determinant(R) < 0.0) {
    std::ostringstream s;
    s << what << " has a rectification matrix R that is not a rotation (|R R^T - I| = "
      << off_identity << ", det " << cv::determinant(R) << ")";
    return Status::Error(s.str());
  }
  return checkRectificationMapping(info, what);
}

Status stereoGeometryFromCameraInfo(const sensor_msgs::CameraInfo& left_info,
                                    const sensor_msgs::CameraInfo& right_info,
                                    const cv::Size& left_image_size,
                                    const cv::Size& right_image_size, StereoGeometry* geometry) {
  Status status = checkCameraInfo(left_info, left_image_size, "left");
  if (!status) return status;
  status = checkCameraInfo(right_info, right_image_size, "right");
  if (!status) return status;
  if (left_image_size != right_image_size) {
    return Status::Error("left image is " + sizeText(left_image_size.width, left_image_size.height) +
                         " but right image is " +
                         sizeText(right_image_size.width, right_image_size.height));
  }
  // A rectified pair shares its focal lengths and its rows (same fy, cy).
  const double fx = left_info.P[0], fy = left_info.P[5];
  if (std::fabs(right_info.P[0] - fx) > 0.01 * fx || std::fabs(right_info.P[5] - fy) > 0.01 * fy) {
    std::ostringstream s;
    s << "left and right focal lengths differ (P[0], P[5]: " << fx << ", " << fy << " vs "
      << right_info.P[0] << ", " << right_info.P[5]
      << "): not the projections of one rectified pair";
    return Status::Error(s.str());
  }
  if (std::fabs(right_info.P[6] - left_info.P[6]) > 1.0) {
    std::ostringstream s;
    s << "left and right principal rows differ (P[6] = " << left_info.P[6] << " vs "
      << right_info.P[6] << "): rows of the pair do not correspond (not rectified?)";
    return Status::Error(s.str());
  }
  const double tx = right_info.P[3], ty = right_info.P[7];
  if (tx == 0.0 && ty != 0.0) {
    return Status::Error("vertical stereo (right camera_info P[3] = 0, P[7] = " +
                         std::to_string(ty) + ") is not supported: the pair must be side by side");
  }
  if (std::fabs(ty) > 1e-3 * std::fabs(tx)) {
    std::ostringstream s;
    s << "right camera_info P[7] = " << ty << " next to P[3] = " << tx
      << ": the pair is not rectified horizontally";
    return Status::Error(s.str());
  }
  const double baseline = -tx / right_info.P[0];
  if (baseline == 0.0) {
    return Status::Error(
        "zero baseline: right camera_info P[3] (= -fx * baseline) is 0, depth is undefined");
  }
  if (baseline < 0.0) {
    std::ostringstream s;
    s << "negative baseline " << baseline << " (right camera_info P[3] = " << tx
      << " must be -fx * baseline < 0): left and right cameras swapped?";
    return Status::Error(s.str());
  }
  if (baseline > 1e4) {
    std::ostringstream s;
    s << "implausible baseline " << baseline << " (right camera_info P[3] = " << tx
      << ", P[0] = " << right_info.P[0] << ")";
    return Status::Error(s.str());
  }
  geometry->fx = fx;
  geometry->fy = fy;
  geometry->cx_left = left_info.P[2];
  geometry->cy_left = left_info.P[6];
  geometry->cx_right = right_info.P[2];
  geometry->baseline = baseline;
  geometry->size = left_image_size;
  return Status::Ok();
}

}  // namespace embedded_stereo
