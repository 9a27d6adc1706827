// What the demo recorder writes: colour-mapped disparity and depth images, a PLY point cloud
// and the run summary (frames, rates, latency, density, bad-pixel rate).
#pragma once

#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "embedded_stereo/core/status.h"

namespace embedded_stereo {
namespace tools {

// Colour map of a CV_32FC1 image (disparity in pixels, or depth in metres): values from `low`
// (blue) to `high` (red) through cv::COLORMAP_JET, clamped to [low, high], reversed when
// `invert` (near = red for depth); NaN / inf are black. Returns CV_8UC3 (BGR).
cv::Mat colourMap(const cv::Mat& values, double low, double high, bool invert = false);

// The `low_percent` and `high_percent` percentiles of the finite values of a CV_32FC1 image
// (for a robust colour range); false if it has none.
bool finitePercentiles(const cv::Mat& values, double low_percent, double high_percent,
                       double* low, double* high);

// Writes the finite points of an organized cloud (xyz: CV_32FC3 metres, bgr: CV_8UC3 of the
// same size, or empty for white) as a binary little-endian PLY with x y z (float) and
// red green blue (uchar). `points_written` (optional) counts them.
Status writePly(const std::string& path, const cv::Mat& xyz, const cv::Mat& bgr,
                int* points_written = nullptr);

// Running statistics of one quantity (latencies, rates).
struct SampleSummary {
  int count = 0;
  double mean = 0, median = 0, max = 0;
};
SampleSummary summarize(std::vector<double> samples);

// Everything the demo reports.
struct DemoSummary {
  int input_frames = 0;       // left/image_raw messages seen
  int disparity_frames = 0;   // disparity messages
  int depth_frames = 0;       // depth messages
  int cloud_frames = 0;       // points2 messages
  int statistics_frames = 0;  // statistics messages
  double input_rate_hz = 0;   // arrival rate of left/image_raw (wall clock)
  double output_rate_hz = 0;  // arrival rate of points2 (wall clock)
  SampleSummary disparity_latency_ms;  // image_raw arrival -> disparity arrival, same stamp
  SampleSummary cloud_latency_ms;      // image_raw arrival -> points2 arrival, same stamp
  SampleSummary matching_time_ms;      // from the statistics messages
  SampleSummary filter_time_ms;
  std::string backend;
  int width = 0, height = 0;
  double density = 0;          // valid disparities / pixels, last frame
  bool has_ground_truth = false;
  int gt_pixels = 0;           // pixels with known ground truth
  double gt_density = 0;       // valid / known-gt pixels
  double bad_pixel_rate = 0;   // |d - gt| > 1 among valid known-gt pixels
  double mean_abs_error = 0;   // pixels, valid known-gt pixels
  int points = 0;              // finite points written to points.ply
  bool complete = false;       // every output was received before the timeout
};

// The summary as JSON (one object) and as aligned "key: value" text lines.
std::string toJson(const DemoSummary& s);
std::string toText(const DemoSummary& s);

}  // namespace tools
}  // namespace embedded_stereo
