// Camera calibration YAML (the camera_calibration / camera_info_manager format: image_width,
// image_height, camera_name, camera_matrix, distortion_model, distortion_coefficients,
// rectification_matrix, projection_matrix; matrices as {rows, cols, data}) <-> CameraInfo.
#pragma once

#include <string>

#include <sensor_msgs/CameraInfo.h>

#include "embedded_stereo/core/status.h"

namespace embedded_stereo {
namespace tools {

// Parses calibration YAML text into `info` (header left untouched) and, if not null, the
// camera name. Checks sizes (3x3 K and R, 3x4 P, 1xN D) and positive image size; `source`
// names the text in error messages.
Status parseCameraInfoYaml(const std::string& yaml_text, const std::string& source,
                           sensor_msgs::CameraInfo* info, std::string* camera_name = nullptr);
// Reads and parses a calibration file.
Status loadCameraInfoYaml(const std::string& path, sensor_msgs::CameraInfo* info,
                          std::string* camera_name = nullptr);

// Writes `info` as calibration YAML that parseCameraInfoYaml() and camera_info_manager read.
std::string toCameraInfoYaml(const sensor_msgs::CameraInfo& info, const std::string& camera_name);
Status saveCameraInfoYaml(const std::string& path, const sensor_msgs::CameraInfo& info,
                          const std::string& camera_name);

// Calibration of an ideal rectified pinhole camera: focal length f (pixels), principal point
// (cx, cy), no distortion, R = I, and P = [f 0 cx Tx; 0 f cy 0; 0 0 1 0] with Tx = -f * baseline
// for the right camera of a pair (baseline in metres; 0 for the left camera).
sensor_msgs::CameraInfo makeRectifiedCameraInfo(int width, int height, double f, double cx,
                                                double cy, double baseline);

}  // namespace tools
}  // namespace embedded_stereo
