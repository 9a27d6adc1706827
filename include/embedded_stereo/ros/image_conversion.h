// Conversions between sensor_msgs/Image and cv::Mat used by every nodelet, without cv_bridge
// exceptions: bad input returns a Status naming the problem.
#pragma once

#include <string>

#include <opencv2/core.hpp>
#include <sensor_msgs/Image.h>
#include <std_msgs/Header.h>

#include "embedded_stereo/core/grey_image.h"
#include "embedded_stereo/core/status.h"

namespace embedded_stereo {

// Encoding name of a sensor_msgs/Image (as sensor_msgs/image_encodings spells it) to the
// core's PixelEncoding; anything the matcher does not accept is an error listing the
// accepted encodings.
Status pixelEncodingFromName(const std::string& encoding, PixelEncoding* out);

// Header (no copy) of the pixels of `image`, checked: encoding accepted by
// pixelEncodingFromName(), little-endian, step and data size consistent with width and
// height. The Mat points into image.data: `image` must outlive it.
Status viewImage(const sensor_msgs::Image& image, cv::Mat* view, PixelEncoding* encoding);

// Header (no copy) of `image` checked to have exactly `encoding` (e.g. "32FC1") and the
// OpenCV type `cv_type`. An empty image (width or height 0) gives an empty Mat when
// `allow_empty`, an error otherwise. `what` names the image in error messages.
Status viewImageAs(const sensor_msgs::Image& image, const std::string& encoding, int cv_type,
                   bool allow_empty, const std::string& what, cv::Mat* view);

// Copies `mat` (any type, continuous or not) into `image` with the given encoding and header;
// step = cols * element size. An empty Mat gives an empty image (width = height = 0).
void toImageMessage(const cv::Mat& mat, const std::string& encoding,
                    const std_msgs::Header& header, sensor_msgs::Image* image);

}  // namespace embedded_stereo
