// Stereo geometry of a rectified pair read from its two sensor_msgs/CameraInfo, and the checks
// that reject a calibration the pipeline cannot use (with the reason, never an assert).
#pragma once

#include <string>

#include <opencv2/core.hpp>
#include <sensor_msgs/CameraInfo.h>

#include "embedded_stereo/core/status.h"

namespace embedded_stereo {

// What depth, disparity and point-cloud conversions need from the rectified projections.
// Taken from the projection matrices P (not K), since the images are rectified.
struct StereoGeometry {
  double fx = 0.0;        // left P[0], focal length along x, pixels
  double fy = 0.0;        // left P[5], focal length along y, pixels
  double cx_left = 0.0;   // left P[2], principal point x, pixels
  double cy_left = 0.0;   // left P[6], principal point y, pixels
  double cx_right = 0.0;  // right P[2], principal point x, pixels
  // Baseline T = -P_right[3] / P_right[0], in the calibration's length unit (metres for
  // REP 103 calibrations). Positive for a left camera left of the right one.
  double baseline = 0.0;
  cv::Size size;          // image size, pixels (the same for both cameras)
};

// Checks one camera_info against the image it belongs to, as far as the disparity, depth and
// point-cloud stages use it (its projection P): size given (width, height > 0) and equal to
// `image_size`, no binning or ROI, every P entry finite, P not all zero, positive focal
// lengths P[0], P[5] of plausible size (at most 1000 image widths) and aspect (within 1:5),
// principal point P[2], P[6] at most one image size outside the image, no skew, last row
// [0 0 1 0]. `side` ("left", "right") names the camera in the message.
Status checkCameraInfo(const sensor_msgs::CameraInfo& info, const cv::Size& image_size,
                       const std::string& side);

// Checks what calibrated rectification uses on top of checkCameraInfo(): K, D and R finite,
// K a plausible pinhole matrix as P, R a rotation, and a plausible mapping: the central half
// of the rectified image, mapped to raw pixels as cv::initUndistortRectifyMap does with K, D,
// R, P, lands inside the raw image without folds. So NaN or huge distortion coefficients are
// refused instead of giving garbage images, while real lenses pass.
Status checkRectificationCalibration(const sensor_msgs::CameraInfo& info,
                                     const cv::Size& image_size, const std::string& side);

// Checks both camera_infos (checkCameraInfo), that they describe one rectified side-by-side
// pair (focal lengths within 1 %, principal rows P[6] within 1 px, right P[7] about 0), the
// baseline (zero: error; negative: error, left and right are probably swapped; over 1e4:
// implausible) and fills `geometry`. Different frame_ids are normal
// for two cameras and are not checked.
Status stereoGeometryFromCameraInfo(const sensor_msgs::CameraInfo& left_info,
                                    const sensor_msgs::CameraInfo& right_info,
                                    const cv::Size& left_image_size,
                                    const cv::Size& right_image_size, StereoGeometry* geometry);

}  // namespace embedded_stereo
