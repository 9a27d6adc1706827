// The stereo_calibrate command: chessboard pairs -> camera_calibration YAMLs (left.yaml,
// right.yaml) for calibrated rectification, and the table of the chessboard corners' vertical
// residual without correction, after the affine correction estimated from image features, and
// after calibrated rectification.
#pragma once

#include <iostream>
#include <string>
#include <vector>

#include <sensor_msgs/CameraInfo.h>

#include "embedded_stereo/core/calibration/chessboard_calibration.h"
#include "embedded_stereo/core/rectification/affine_estimation.h"
#include "embedded_stereo/core/status.h"

namespace embedded_stereo {
namespace tools {

// The camera_info of one calibrated camera: K, D (plumb_bob), R, P and the image size.
sensor_msgs::CameraInfo cameraInfoFromCalibration(const CameraCalibration& camera,
                                                  const cv::Size& image_size);

// Checks a pair of camera_infos as the pipeline does before it uses them (calibrated
// rectification of each camera, one rectified pair with a positive baseline); `baseline`
// (may be null) receives the pair's baseline.
Status checkCalibratedPair(const sensor_msgs::CameraInfo& left, const sensor_msgs::CameraInfo& right,
                           double* baseline = nullptr);

// Vertical residual |y_left - y_right| of every chessboard corner of the calibration's views.
struct RigResidualTable {
  VerticalMisalignment none;        // the raw corners as found
  VerticalMisalignment affine;      // the raw corners after the estimated affine correction
  VerticalMisalignment calibrated;  // the corners rectified with the calibration's K, D, R, P
  AffineEstimate affine_estimate;   // estimated from image features of the pairs, not corners
};

// The affine estimate's options stereo_calibrate uses unless told otherwise: ORB, 1000
// features per image (enough for the 13 pairs together, and quick: the estimate takes about
// 2 s here), the core's defaults otherwise.
AffineEstimationOptions stereoCalibrateAffineOptions();

// Fills the table for `views` (chessboard corners) under `calibration`, estimating the affine
// correction from the features of `pairs` (the images) with `affine_options`.
Status measureRigResiduals(const std::vector<ChessboardPair>& pairs,
                           const std::vector<ChessboardCorners>& views,
                           const StereoCalibration& calibration,
                           const AffineEstimationOptions& affine_options, RigResidualTable* table);

// The table as Markdown (correction | median | p95 | corners), with the affine estimate's
// verdict (sufficient or not) below it.
std::string rigResidualTableText(const RigResidualTable& table);

// Reads an OpenCV image list (cv::FileStorage XML or YAML with a sequence `imagelist` of file
// names, left and right alternating, as OpenCV's stereo_calib.xml); relative names are taken
// relative to the list's folder.
Status readStereoImageList(const std::string& path, std::vector<std::string>* lefts,
                           std::vector<std::string>* rights);

// Usage text of stereo_calibrate.
std::string stereoCalibrateUsage();

// Runs `stereo_calibrate argv[1..]`: the report on `out`, errors and usage on `err`.
// Returns kExitOk (0), kExitFailure (1: unreadable image or list, calibration failed or refused
// by the pipeline's checks, files not written) or kExitBadUsage (2: bad arguments) of
// stereo_match.h.
int runStereoCalibrate(int argc, const char* const* argv, std::ostream& out = std::cout,
                       std::ostream& err = std::cerr);

}  // namespace tools
}  // namespace embedded_stereo
