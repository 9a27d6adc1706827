// The capture nodelet's parameters: the source options (StereoSourceOptions, one private
// parameter per field, same name) and the nodelet's own settings, read in one place.
#pragma once

#include <string>

#include <ros/ros.h>

#include "embedded_stereo/capture/stereo_source_options.h"

namespace embedded_stereo {

struct CaptureNodeletSettings {
  StereoSourceOptions source;
  std::string left_frame_id = "left_camera_optical_frame";    // REP 103 optical frame of the left view
  std::string right_frame_id = "right_camera_optical_frame";  // ... of the right view
  std::string left_camera_name = "left", right_camera_name = "right";  // camera_info_manager names
  std::string left_camera_info_url, right_camera_info_url;    // "" = uncalibrated
  double retry_period = 1.0;  // seconds between attempts to open a failed source, > 0
  double grab_timeout = 0.0;  // seconds a grab may wait; 0 = max(1, 2 / rate)
  // Recordings (files source): seconds the subscribers of both views must hold still before
  // the first pair, 0..60.
  double start_settle = 1.0;
};

// Reads the private parameters (defaults as in CaptureNodeletSettings and StereoSourceOptions).
inline CaptureNodeletSettings readCaptureSettings(const ros::NodeHandle& p) {
  CaptureNodeletSettings s;
  StereoSourceOptions& o = s.source;
  p.param("source", o.source, o.source);
  p.param("left_device", o.left_device, o.left_device);
  p.param("right_device", o.right_device, o.right_device);
  p.param("device", o.device, o.device);
  p.param("width", o.width, o.width);
  p.param("height", o.height, o.height);
  p.param("rate", o.rate, o.rate);
  p.param("pixel_format", o.pixel_format, o.pixel_format);
  p.param("bayer_pattern", o.bayer_pattern, o.bayer_pattern);
  p.param("max_skew", o.max_skew, o.max_skew);
  p.param("buffers", o.buffers, o.buffers);
  p.param("left_pattern", o.left_pattern, o.left_pattern);
  p.param("right_pattern", o.right_pattern, o.right_pattern);
  p.param("start_index", o.start_index, o.start_index);
  p.param("video", o.video, o.video);
  p.param("loop", o.loop, o.loop);
  p.param("fpga_device", o.fpga_device, o.fpga_device);
  p.param("left_frame_id", s.left_frame_id, s.left_frame_id);
  p.param("right_frame_id", s.right_frame_id, s.right_frame_id);
  p.param("left_camera_name", s.left_camera_name, s.left_camera_name);
  p.param("right_camera_name", s.right_camera_name, s.right_camera_name);
  p.param("left_camera_info_url", s.left_camera_info_url, s.left_camera_info_url);
  p.param("right_camera_info_url", s.right_camera_info_url, s.right_camera_info_url);
  p.param("retry_period", s.retry_period, s.retry_period);
  p.param("grab_timeout", s.grab_timeout, s.grab_timeout);
  p.param("start_settle", s.start_settle, s.start_settle);
  return s;
}

// The time a grab may wait for the next pair, seconds.
inline double effectiveGrabTimeout(const CaptureNodeletSettings& s) {
  if (s.grab_timeout > 0) return s.grab_timeout;
  const double two_periods = s.source.rate > 0 ? 2.0 / s.source.rate : 0.0;
  return two_periods > 1.0 ? two_periods : 1.0;
}

}  // namespace embedded_stereo
