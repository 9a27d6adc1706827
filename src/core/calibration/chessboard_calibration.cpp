// Chessboard stereo calibration: corner finding, cv::calibrateCamera per camera,
// cv::stereoCalibrate, cv::stereoRectify, and the rectified corners' row misalignment.
#include "embedded_stereo/core/calibration/chessboard_calibration.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>

namespace embedded_stereo {
namespace {

constexpr int kMinimumViews = 3;

Status toGrey(const cv::Mat& image, const std::string& what, cv::Mat* grey) {
  if (image.empty()) return Status::Error(what + " is empty");
  if (image.depth() != CV_8U) return Status::Error(what + " is not an 8-bit image");
  if (image.channels() == 1) {
    *grey = image;
  } else if (image.channels() == 3) {
    cv::cvtColor(image, *grey, cv::COLOR_BGR2GRAY);
  } else if (image.channels() == 4) {
    cv::cvtColor(image, *grey, cv::COLOR_BGRA2GRAY);
  } else {
    return Status::Error(what + " has " + std::to_string(image.channels()) +
                         " channels (1, 3 or 4 expected)");
  }
  return Status::Ok();
}

// Inner corners of one view, refined to subpixel; false if the board is not found completely.
bool findBoard(const cv::Mat& grey, const cv::Size& board_size, std::vector<cv::Point2f>* corners) {
  corners->clear();
  const int flags = cv::CALIB_CB_ADAPTIVE_THRESH | cv::CALIB_CB_NORMALIZE_IMAGE;
  if (!cv::findChessboardCorners(grey, board_size, *corners, flags)) return false;
  if (static_cast<int>(corners->size()) != board_size.area()) return false;
  cv::cornerSubPix(grey, *corners, cv::Size(11, 11), cv::Size(-1, -1),
                   cv::TermCriteria(cv::TermCriteria::EPS + cv::TermCriteria::COUNT, 30, 0.01));
  return true;
}

// The board's corner positions in its own plane (z = 0), row by row like the image corners.
std::vector<cv::Point3f> boardPoints(const cv::Size& board_size, double square_size) {
  std::vector<cv::Point3f> points;
  points.reserve(board_size.area());
  for (int row = 0; row < board_size.height; ++row) {
    for (int column = 0; column < board_size.width; ++column) {
      points.emplace_back(static_cast<float>(column * square_size),
                          static_cast<float>(row * square_size), 0.0f);
    }
  }
  return points;
}

std::string matrixText(const cv::Mat& m) {
  std::ostringstream text;
  text << m.reshape(1, 1);
  return text.str();
}

}  // namespace

Status checkChessboardCalibrationOptions(const ChessboardCalibrationOptions& options) {
  if (options.board_size.width < 2 || options.board_size.height < 2) {
    return Status::Error("board size " + std::to_string(options.board_size.width) + "x" +
                         std::to_string(options.board_size.height) +
                         ": at least 2x2 inner corners are needed");
  }
  if (!std::isfinite(options.square_size) || !(options.square_size > 0)) {
    return Status::Error("square size must be a finite length > 0");
  }
  if (!(options.alpha == -1.0 || (options.alpha >= 0.0 && options.alpha <= 1.0))) {
    return Status::Error("alpha must be in [0, 1] (or -1 for OpenCV's default scaling)");
  }
  return Status::Ok();
}

Status findChessboardPairCorners(const ChessboardPair& pair, const cv::Size& board_size,
                                 ChessboardCorners* corners, bool* found, std::string* reason) {
  *found = false;
  reason->clear();
  corners->name = pair.name;
  corners->left.clear();
  corners->right.clear();
  cv::Mat left, right;
  Status s = toGrey(pair.left, "left image of '" + pair.name + "'", &left);
  if (s.ok()) s = toGrey(pair.right, "right image of '" + pair.name + "'", &right);
  if (!s.ok()) return s;
  if (left.size() != right.size()) {
    return Status::Error("'" + pair.name + "': left and right images differ in size");
  }
  try {
    const bool in_left = findBoard(left, board_size, &corners->left);
    const bool in_right = findBoard(right, board_size, &corners->right);
    if (!in_left || !in_right) {
      *reason = std::string("board not found in the ") +
                (!in_left && !in_right ? "left and right views" : !in_left ? "left view" : "right view");
      return Status::Ok();
    }
  } catch (const cv::Exception& e) {
    return Status::Error("'" + pair.name + "': corner finding failed: " + e.what());
  }
  // A board with an odd and an even number of corners looks the same turned by 180 degrees,
  // so the two views may number the corners in opposite orders: make them agree.
  const cv::Point2f left_direction = corners->left.back() - corners->left.front();
  const cv::Point2f right_direction = corners->right.back() - corners->right.front();
  if (left_direction.dot(right_direction) < 0) {
    std::reverse(corners->right.begin(), corners->right.end());
  }
  *found = true;
  return Status::Ok();
}

Status calibrateStereoFromCorners(const std::vector<ChessboardCorners>& views,
                                  const cv::Size& image_size,
                                  const ChessboardCalibrationOptions& options,
                                  StereoCalibration* calibration) {
  Status s = checkChessboardCalibrationOptions(options);
  if (!s.ok()) return s;
  if (image_size.width <= 0 || image_size.height <= 0) {
    return Status::Error("image size must be positive");
  }
  if (static_cast<int>(views.size()) < kMinimumViews) {
    return Status::Error("only " + std::to_string(views.size()) +
                         " pairs show the board in both views; at least " +
                         std::to_string(kMinimumViews) + " are needed");
  }
  const size_t corner_count = static_cast<size_t>(options.board_size.area());
  std::vector<std::vector<cv::Point2f>> left_points, right_points;
  for (const ChessboardCorners& view : views) {
    if (view.left.size() != corner_count || view.right.size() != corner_count) {
      return Status::Error("'" + view.name + "': expected " + std::to_string(corner_count) +
                           " corners per view");
    }
    left_points.push_back(view.left);
    right_points.push_back(view.right);
  }
  const std::vector<std::vector<cv::Point3f>> object_points(
      views.size(), boardPoints(options.board_size, options.square_size));

  StereoCalibration result;
  result.image_size = image_size;
  result.views = views;
  try {
    // Each camera alone first (a good start for the joint fit), then both cameras with the
    // rig's rotation and translation, intrinsics refined together.
    std::vector<cv::Mat> rotations, translations;
    result.left.K = cv::Mat::eye(3, 3, CV_64F);
    result.right.K = cv::Mat::eye(3, 3, CV_64F);
    result.left.D = cv::Mat::zeros(1, 5, CV_64F);
    result.right.D = cv::Mat::zeros(1, 5, CV_64F);
    result.left_rms = cv::calibrateCamera(object_points, left_points, image_size, result.left.K,
                                          result.left.D, rotations, translations);
    result.right_rms = cv::calibrateCamera(object_points, right_points, image_size,
                                           result.right.K, result.right.D, rotations,
                                           translations);
    cv::Mat essential, fundamental;
    result.rms = cv::stereoCalibrate(
        object_points, left_points, right_points, result.left.K, result.left.D, result.right.K,
        result.right.D, image_size, result.rotation, result.translation, essential, fundamental,
        cv::CALIB_USE_INTRINSIC_GUESS,
        cv::TermCriteria(cv::TermCriteria::COUNT + cv::TermCriteria::EPS, 100, 1e-6));
    cv::Mat Q;
    cv::stereoRectify(result.left.K, result.left.D, result.right.K, result.right.D, image_size,
                      result.rotation, result.translation, result.left.R, result.right.R,
                      result.left.P, result.right.P, Q, cv::CALIB_ZERO_DISPARITY, options.alpha,
                      image_size);
  } catch (const cv::Exception& e) {
    return Status::Error(std::string("calibration failed: ") + e.what());
  }
  for (CameraCalibration* camera : {&result.left, &result.right}) {
    for (cv::Mat* m : {&camera->K, &camera->D, &camera->R, &camera->P}) {
      m->convertTo(*m, CV_64F);
    }
    camera->D = camera->D.reshape(1, 1);
  }
  result.rotation.convertTo(result.rotation, CV_64F);
  result.translation.convertTo(result.translation, CV_64F);
  result.baseline = cv::norm(result.translation);
  if (!std::isfinite(result.rms) || !cv::checkRange(result.left.P) || !cv::checkRange(result.right.P)) {
    return Status::Error("calibration failed: the fit did not converge");
  }
  // A side-by-side rig: the rectified right camera sits on the left camera's +x axis.
  const double tx = result.right.P.at<double>(0, 3), ty = result.right.P.at<double>(1, 3);
  if (std::abs(ty) > std::abs(tx)) {
    return Status::Error("the cameras are stacked vertically (translation " +
                         matrixText(result.translation) + "), not a side-by-side pair");
  }
  if (tx >= 0) {
    return Status::Error("the right camera is left of the left camera (translation " +
                         matrixText(result.translation) + "): left and right swapped?");
  }
  *calibration = std::move(result);
  return Status::Ok();
}

Status calibrateStereoFromChessboards(const std::vector<ChessboardPair>& pairs,
                                      const ChessboardCalibrationOptions& options,
                                      StereoCalibration* calibration) {
  Status s = checkChessboardCalibrationOptions(options);
  if (!s.ok()) return s;
  if (pairs.empty()) return Status::Error("no image pairs");
  const cv::Size image_size = pairs.front().left.size();
  std::vector<ChessboardCorners> views;
  std::vector<std::string> skipped;
  for (const ChessboardPair& pair : pairs) {
    if (pair.left.size() != image_size || pair.right.size() != image_size) {
      return Status::Error("'" + pair.name + "': image size differs from the first pair's " +
                           std::to_string(image_size.width) + "x" +
                           std::to_string(image_size.height));
    }
    ChessboardCorners corners;
    bool found = false;
    std::string reason;
    s = findChessboardPairCorners(pair, options.board_size, &corners, &found, &reason);
    if (!s.ok()) return s;
    if (found) {
      views.push_back(std::move(corners));
    } else {
      skipped.push_back(pair.name + ": " + reason);
    }
  }
  s = calibrateStereoFromCorners(views, image_size, options, calibration);
  if (!s.ok()) {
    std::string message = s.message();
    if (!skipped.empty()) {
      message += " (skipped: ";
      for (size_t i = 0; i < skipped.size(); ++i) message += (i ? "; " : "") + skipped[i];
      message += ")";
    }
    return Status::Error(message);
  }
  calibration->skipped = std::move(skipped);
  return Status::Ok();
}

VerticalMisalignment rowMisalignment(const std::vector<cv::Point2f>& left,
                                     const std::vector<cv::Point2f>& right) {
  VerticalMisalignment result;
  const size_t n = std::min(left.size(), right.size());
  if (n == 0) return result;
  std::vector<double> dy(n);
  for (size_t i = 0; i < n; ++i) dy[i] = std::abs(static_cast<double>(left[i].y) - right[i].y);
  std::sort(dy.begin(), dy.end());
  result.points = static_cast<int>(n);
  // Quantiles interpolated linearly between the sorted values, as verticalMisalignment()'s.
  const auto quantile = [&dy](double q) {
    const double position = q * static_cast<double>(dy.size() - 1);
    const size_t below = static_cast<size_t>(std::floor(position));
    const size_t above = std::min(below + 1, dy.size() - 1);
    return dy[below] + (position - static_cast<double>(below)) * (dy[above] - dy[below]);
  };
  result.median = quantile(0.5);
  result.p95 = quantile(0.95);
  return result;
}

Status rectifiedMisalignment(const std::vector<ChessboardCorners>& views,
                             const StereoCalibration& calibration, VerticalMisalignment* misalignment,
                             std::vector<cv::Point2f>* left_rectified,
                             std::vector<cv::Point2f>* right_rectified) {
  std::vector<cv::Point2f> left, right;
  allCorners(views, &left, &right);
  std::vector<cv::Point2f> left_out, right_out;
  if (!left.empty()) {
    try {
      cv::undistortPoints(left, left_out, calibration.left.K, calibration.left.D,
                          calibration.left.R, calibration.left.P);
      cv::undistortPoints(right, right_out, calibration.right.K, calibration.right.D,
                          calibration.right.R, calibration.right.P);
    } catch (const cv::Exception& e) {
      return Status::Error(std::string("cannot rectify the corners: ") + e.what());
    }
  }
  *misalignment = rowMisalignment(left_out, right_out);
  if (left_rectified) *left_rectified = std::move(left_out);
  if (right_rectified) *right_rectified = std::move(right_out);
  return Status::Ok();
}

void allCorners(const std::vector<ChessboardCorners>& views, std::vector<cv::Point2f>* left,
                std::vector<cv::Point2f>* right) {
  left->clear();
  right->clear();
  for (const ChessboardCorners& view : views) {
    const size_t n = std::min(view.left.size(), view.right.size());
    left->insert(left->end(), view.left.begin(), view.left.begin() + n);
    right->insert(right->end(), view.right.begin(), view.right.begin() + n);
  }
}

}  // namespace embedded_stereo
