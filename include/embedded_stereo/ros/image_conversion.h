// Conversions between sensor_msgs/Image and cv::Mat used by every nodelet, without cv_bridge
// exceptions: bad input returns a Status naming the problem.
#pragma once

#include <cstdint>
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

// Default of every nodelet's `max_image_pixels`: 8 Mi pixels (3840x2160 fits). Frames beyond
// it are refused before any work: roscpp serializes a message for subscribers in other
// processes while holding a lock that every publisher of the process needs, the nodelet
// manager's bond heartbeats included, so one huge output (points2 takes 16 bytes a pixel: an
// 8000x8000 frame gives 1 GB) stalls the heartbeats past their 4 s timeout, and every nodelet
// is unloaded. At the default, points2 is at most 134 MB.
constexpr int64_t kDefaultMaxImagePixels = int64_t(8) << 20;

// Refuses an image of width x height pixels beyond `max_pixels`, with the reason; `what`
// names the image ("left image").
Status checkImageSize(uint64_t width, uint64_t height, int64_t max_pixels, const std::string& what);

// Header (no copy) of the pixels of `image`, checked: encoding accepted by
// pixelEncodingFromName(), little-endian, step and data size consistent with width and
// height. The Mat points into image.data: `image` must outlive it.
Status viewImage(const sensor_msgs::Image& image, cv::Mat* view, PixelEncoding* encoding);

// Header (no copy) of `image` checked to have exactly `encoding` (e.g. "32FC1") and the
// OpenCV type `cv_type`. An empty image (width or height 0) gives an empty Mat when
// `allow_empty`, an error otherwise. `what` names the image in error messages.
Status viewImageAs(const sensor_msgs::Image& image, const std::string& encoding, int cv_type,
                   bool allow_empty, const std::string& what, cv::Mat* view);

// Sizes `image` for a rows x cols image of `cv_type` in `encoding` (rows packed, step = cols *
// element size, this machine's byte order), sets its header, and returns a view of its data to
// write the pixels into. A message that already had that size (one from a MessagePool) keeps
// its buffer: nothing is allocated or cleared.
cv::Mat imageMessageView(int rows, int cols, int cv_type, const std::string& encoding,
                         const std_msgs::Header& header, sensor_msgs::Image* image);

// Copies `mat` (any type, continuous or not) into `image` with the given encoding and header;
// step = cols * element size. An empty Mat gives an empty image (width = height = 0).
void toImageMessage(const cv::Mat& mat, const std::string& encoding,
                    const std_msgs::Header& header, sensor_msgs::Image* image);

}  // namespace embedded_stereo
