// Stereo calibration of a rig from chessboard pairs (OpenCV calib3d): the board's inner
// corners found in both views of each pair (pairs where either view fails are skipped and
// named), each camera calibrated on its own (pinhole, plumb_bob distortion k1 k2 p1 p2 k3), then
// both together with the rig's rotation and translation (cv::stereoCalibrate, intrinsics
// refined), then rectified (cv::stereoRectify, zero disparity at infinity): per camera K, D,
// R and the 3x4 projection P that sensor_msgs/CameraInfo carries.
// Also the vertical residual of the corners after rectification, the measure of how well
// the calibration makes corresponding points share a row.
#pragma once

#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "embedded_stereo/core/rectification/affine_estimation.h"
#include "embedded_stereo/core/status.h"

namespace embedded_stereo {

struct ChessboardCalibrationOptions {
  // Inner corners of the board, columns x rows (squares minus one each way); OpenCV's sample
  // rig (opencv-doc's left01.jpg ... right14.jpg) shows a 9 x 6 board. Both >= 2.
  cv::Size board_size{9, 6};
  // Side of one square, in the length unit of the calibration (metres for ROS, REP 103): the
  // baseline and P's Tx come out in it. > 0.
  double square_size = 0.025;
  // Free scaling of cv::stereoRectify: 0 = the rectified images show only valid pixels,
  // 1 = every raw pixel is kept (black borders), in between scales between. [0, 1], or -1 for
  // OpenCV's default scaling.
  double alpha = 0.0;
};

// One image pair of the board: the images (grey or colour, 8-bit, the same size for every
// pair) and a name for messages (e.g. the left file name).
struct ChessboardPair {
  std::string name;
  cv::Mat left, right;
};

// The board's inner corners in both views of one pair, in the same order (row by row as
// cv::findChessboardCorners returns them, refined to subpixel; the right view's reversed when
// it numbered the board from the opposite end), raw image pixels.
struct ChessboardCorners {
  std::string name;
  std::vector<cv::Point2f> left, right;
};

// One camera of a rectified pair, as sensor_msgs/CameraInfo holds it (all CV_64F).
struct CameraCalibration {
  cv::Mat K;  // 3x3 camera matrix of the raw image
  cv::Mat D;  // 1x5 plumb_bob distortion k1, k2, p1, p2, k3
  cv::Mat R;  // 3x3 rectification rotation (raw camera frame -> rectified frame)
  cv::Mat P;  // 3x4 projection of the rectified image; right camera: P(0,3) = -fx * baseline
};

struct StereoCalibration {
  cv::Size image_size;
  CameraCalibration left, right;
  cv::Mat rotation, translation;  // right camera from left camera (cv::stereoCalibrate R, T)
  double baseline = 0.0;          // |T|, in the unit of square_size
  double rms = 0.0;               // stereo reprojection error, pixels (cv::stereoCalibrate)
  double left_rms = 0.0, right_rms = 0.0;  // single-camera reprojection errors, pixels
  std::vector<ChessboardCorners> views;    // the pairs used
  std::vector<std::string> skipped;        // pairs left out, with the reason
};

// Checks the options (board at least 2 x 2, square_size finite and > 0, alpha in [0, 1] or -1).
Status checkChessboardCalibrationOptions(const ChessboardCalibrationOptions& options);

// Finds the board in both views of one pair. Returns false (with `reason`: which view) when
// the board is not found completely in either view; an error Status only for unusable input
// (empty image, unsupported type).
Status findChessboardPairCorners(const ChessboardPair& pair, const cv::Size& board_size,
                                 ChessboardCorners* corners, bool* found, std::string* reason);

// Calibrates from corners already found (every view with board_size.area() corners per
// side). Needs at least 3 views. `calibration->views` becomes `views`, `skipped` is cleared.
Status calibrateStereoFromCorners(const std::vector<ChessboardCorners>& views,
                                  const cv::Size& image_size,
                                  const ChessboardCalibrationOptions& options,
                                  StereoCalibration* calibration);

// Finds the board in every pair (skipping, and listing in `calibration->skipped`, pairs where
// either view fails) and calibrates from the pairs where both views show it.
Status calibrateStereoFromChessboards(const std::vector<ChessboardPair>& pairs,
                                      const ChessboardCalibrationOptions& options,
                                      StereoCalibration* calibration);

// |y_left - y_right| of corresponding points: median, 95th percentile (both interpolated
// linearly between sorted values, as verticalMisalignment() does) and count.
VerticalMisalignment rowMisalignment(const std::vector<cv::Point2f>& left,
                                     const std::vector<cv::Point2f>& right);

// The raw corners of `views` mapped into the rectified images (cv::undistortPoints with each
// camera's K, D, R, P), and their row misalignment. `left_rectified`, `right_rectified` (may
// be null) receive the mapped corners of all views, view after view. Fails on a calibration
// without K, D, R, P.
Status rectifiedMisalignment(const std::vector<ChessboardCorners>& views,
                             const StereoCalibration& calibration, VerticalMisalignment* misalignment,
                             std::vector<cv::Point2f>* left_rectified = nullptr,
                             std::vector<cv::Point2f>* right_rectified = nullptr);

// The corners of all views, view after view, as two point lists (left, right).
void allCorners(const std::vector<ChessboardCorners>& views, std::vector<cv::Point2f>* left,
                std::vector<cv::Point2f>* right);

}  // namespace embedded_stereo
