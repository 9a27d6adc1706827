// Settings of every stereo source kind in one struct (the capture nodelet's parameters, one
// field each), and the one function that validates them. Used by makeStereoSource() and by
// makeFpgaStereoSource() (include/embedded_stereo/capture/fpga_source.h).
#pragma once

#include <string>

#include "embedded_stereo/core/status.h"

namespace embedded_stereo {

struct StereoSourceOptions {
  // Which source: "v4l2" (two devices), "side_by_side" (one device whose frames hold both
  // views), "files" (image-pair sequences or a side-by-side video) or "fpga".
  std::string source = "files";

  // ---- v4l2 and side_by_side devices ----
  std::string left_device = "/dev/video0";   // v4l2: the left camera
  std::string right_device = "/dev/video1";  // v4l2: the right camera
  std::string device = "/dev/video0";        // side_by_side: the one device
  // Requested frame size of each device, pixels (side_by_side: of the whole frame, both views),
  // > 0; the driver's choice must match or open() refuses.
  int width = 640;
  int height = 480;
  // v4l2, side_by_side: requested frames per second (VIDIOC_S_PARM), 0 = driver default.
  // files: pairs per second, paced, 0 = as fast as grab() is called. >= 0.
  double rate = 30.0;
  // Pixel format of the devices (not used by fpga: its cameras are grey): "grey" (8-bit), "yuyv" (YUYV 4:2:2), "mjpeg", or "bayer"
  // (8-bit raw, pattern below).
  std::string pixel_format = "yuyv";
  // Bayer colour filter of pixel_format bayer, as the sensor's first two rows read:
  // "rggb", "bggr", "gbrg" or "grbg". Converted to bgr8.
  std::string bayer_pattern = "grbg";
  // v4l2: largest |left - right| capture-time difference of a pair, seconds, > 0. A pair
  // beyond it is dropped (counted), the older frame discarded and its side grabbed again.
  double max_skew = 0.01;
  // v4l2, side_by_side: driver buffers per device for mmap streaming, 2..32.
  int buffers = 4;

  // ---- files ----
  // Image sequences: a glob ("/data/left*.png", sorted by name) or a printf pattern with one
  // integer conversion ("/data/left%04d.png", from start_index until a file is missing).
  std::string left_pattern;
  std::string right_pattern;
  int start_index = 0;  // first index of printf patterns, >= 0
  // A side-by-side video file (left half | right half), instead of the patterns.
  std::string video;
  // Play the sequence or video again from the start after its end.
  bool loop = true;

  // ---- fpga ----
  // The FPGA's camera interfaces: "shm:NAME" (fpga_emulator), "uio:/dev/uioN" (a board) or
  // "model" (the device model in-process).
  std::string fpga_device = "model";
};

// Checks the fields the chosen source uses (ranges, known names); the others are ignored.
Status validateStereoSourceOptions(const StereoSourceOptions& options);

}  // namespace embedded_stereo
