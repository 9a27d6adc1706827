// Input encodings accepted by the core and their conversion to the grey levels SAD compares.
#pragma once

#include <string>

#include <opencv2/core.hpp>

#include "embedded_stereo/core/status.h"

namespace embedded_stereo {

// Encodings accepted for matching (names as sensor_msgs/image_encodings spells them).
enum class PixelEncoding { kMono8, kMono16, kRgb8, kBgr8, kRgba8, kBgra8 };

// Parses "mono8", "mono16", "rgb8", "bgr8", "rgba8", "bgra8"; anything else is an error that
// lists the accepted ones.
Status parseEncoding(const std::string& name, PixelEncoding* out);
const char* toString(PixelEncoding e);
// Number of channels and OpenCV type of an encoding.
int cvType(PixelEncoding e);

// Grey levels of an image of the given encoding, for matching: CV_8UC1 for 8-bit encodings,
// CV_16UC1 for mono16. Mono input is returned in `grey` as a header of `image` (no copy);
// colour is converted with OpenCV's integer RGB->grey weights into `*buffer` (allocated once,
// then reused) and returned in `grey` as a header of it. `*buffer` is never made a view of
// `image`, so a buffer kept between frames never writes into an input that has been freed or
// still belongs to someone else. Fails if the Mat's type does not match the encoding.
Status toGrey(const cv::Mat& image, PixelEncoding encoding, cv::Mat* buffer, cv::Mat* grey);

}  // namespace embedded_stereo
