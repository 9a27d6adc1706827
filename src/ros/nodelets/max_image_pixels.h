// The private parameter `max_image_pixels` of every nodelet: larger frames are refused before
// any work (see kDefaultMaxImagePixels for why).
#pragma once

#include <cstdint>
#include <string>

#include <ros/ros.h>

#include "embedded_stereo/ros/image_conversion.h"

namespace embedded_stereo {

// Reads ~max_image_pixels (default kDefaultMaxImagePixels). A value < 1 is refused: `error`
// gets the reason and the default is returned.
inline int64_t readMaxImagePixels(const ros::NodeHandle& private_nh, std::string* error) {
  int value = static_cast<int>(kDefaultMaxImagePixels);
  private_nh.param("max_image_pixels", value, value);
  if (value >= 1) return value;
  *error = "max_image_pixels " + std::to_string(value) + " refused: must be >= 1; using " +
           std::to_string(kDefaultMaxImagePixels);
  return kDefaultMaxImagePixels;
}

}  // namespace embedded_stereo
