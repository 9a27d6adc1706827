// Colour maps, PLY writing and the demo summary.
#include "embedded_stereo/tools/demo_outputs.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <sstream>
#include <vector>

#include <opencv2/imgproc.hpp>

namespace embedded_stereo {
namespace tools {

cv::Mat colourMap(const cv::Mat& values, double low, double high, bool invert) {
  CV_Assert(values.type() == CV_32FC1);
  cv::Mat grey(values.size(), CV_8UC1), valid(values.size(), CV_8UC1);
  const double span = high > low ? high - low : 1.0;
  for (int y = 0; y < values.rows; ++y) {
    const float* v = values.ptr<float>(y);
    uint8_t* g = grey.ptr<uint8_t>(y);
    uint8_t* m = valid.ptr<uint8_t>(y);
    for (int x = 0; x < values.cols; ++x) {
      const bool ok = std::isfinite(v[x]);
      double t = ok ? std::clamp((v[x] - low) / span, 0.0, 1.0) : 0.0;
      if (invert) t = 1.0 - t;
      g[x] = static_cast<uint8_t>(std::lround(255.0 * t));
      m[x] = ok ? 255 : 0;
    }
  }
  cv::Mat colour;
  cv::applyColorMap(grey, colour, cv::COLORMAP_JET);
  colour.setTo(cv::Scalar::all(0), valid == 0);
  return colour;
}

bool finitePercentiles(const cv::Mat& values, double low_percent, double high_percent,
                       double* low, double* high) {
  std::vector<float> finite;
  finite.reserve(values.total());
  for (int y = 0; y < values.rows; ++y) {
    const float* v = values.ptr<float>(y);
    for (int x = 0; x < values.cols; ++x) {
      if (std::isfinite(v[x])) finite.push_back(v[x]);
    }
  }
  if (finite.empty()) return false;
  std::sort(finite.begin(), finite.end());
  const auto at = [&finite](double percent) {
    const size_t i = static_cast<size_t>(std::clamp(percent / 100.0, 0.0, 1.0) * (finite.size() - 1));
    return static_cast<double>(finite[i]);
  };
  *low = at(low_percent);
  *high = at(high_percent);
  return true;
}

Status writePly(const std::string& path, const cv::Mat& xyz, const cv::Mat& bgr,
                int* points_written) {
  if (xyz.type() != CV_32FC3) return Status::Error("point cloud must be CV_32FC3");
  if (!bgr.empty() && (bgr.type() != CV_8UC3 || bgr.size() != xyz.size())) {
    return Status::Error("point colours must be CV_8UC3 of the cloud's size");
  }
  std::vector<char> body;
  int count = 0;
  for (int y = 0; y < xyz.rows; ++y) {
    const cv::Vec3f* p = xyz.ptr<cv::Vec3f>(y);
    for (int x = 0; x < xyz.cols; ++x) {
      if (!std::isfinite(p[x][0]) || !std::isfinite(p[x][1]) || !std::isfinite(p[x][2])) continue;
      char record[15];
      std::memcpy(record, &p[x][0], 12);  // x86 and ARM hosts are little endian
      const cv::Vec3b c = bgr.empty() ? cv::Vec3b(255, 255, 255) : bgr.at<cv::Vec3b>(y, x);
      record[12] = static_cast<char>(c[2]);
      record[13] = static_cast<char>(c[1]);
      record[14] = static_cast<char>(c[0]);
      body.insert(body.end(), record, record + 15);
      ++count;
    }
  }
  std::ofstream out(path, std::ios::binary);
  if (!out) return Status::Error("cannot write '" + path + "'");
  out << "ply\nformat binary_little_endian 1.0\ncomment embedded_stereo points2\n"
      << "element vertex " << count << "\nproperty float x\nproperty float y\nproperty float z\n"
      << "property uchar red\nproperty uchar green\nproperty uchar blue\nend_header\n";
  out.write(body.data(), static_cast<std::streamsize>(body.size()));
  if (points_written) *points_written = count;
  return out ? Status::Ok() : Status::Error("write to '" + path + "' failed");
}

SampleSummary summarize(std::vector<double> samples) {
  SampleSummary s;
  s.count = static_cast<int>(samples.size());
  if (samples.empty()) return s;
  std::sort(samples.begin(), samples.end());
  double sum = 0;
  for (double v : samples) sum += v;
  s.mean = sum / samples.size();
  const size_t n = samples.size();
  s.median = n % 2 ? samples[n / 2] : 0.5 * (samples[n / 2 - 1] + samples[n / 2]);
  s.max = samples.back();
  return s;
}

namespace {

// Ordered (key, JSON value) pairs shared by the JSON and text forms.
std::vector<std::pair<std::string, std::string>> fields(const DemoSummary& s) {
  const auto number = [](double v) {
    std::ostringstream o;
    o.precision(6);
    o << (std::isfinite(v) ? v : 0.0);
    return o.str();
  };
  const auto samples = [&number](const SampleSummary& v) {
    return "{\"count\": " + std::to_string(v.count) + ", \"mean\": " + number(v.mean) +
           ", \"median\": " + number(v.median) + ", \"max\": " + number(v.max) + "}";
  };
  return {
      {"complete", s.complete ? "true" : "false"},
      {"image_width", std::to_string(s.width)},
      {"image_height", std::to_string(s.height)},
      {"backend", "\"" + s.backend + "\""},
      {"input_frames", std::to_string(s.input_frames)},
      {"disparity_frames", std::to_string(s.disparity_frames)},
      {"depth_frames", std::to_string(s.depth_frames)},
      {"cloud_frames", std::to_string(s.cloud_frames)},
      {"statistics_frames", std::to_string(s.statistics_frames)},
      {"input_rate_hz", number(s.input_rate_hz)},
      {"output_rate_hz", number(s.output_rate_hz)},
      {"disparity_latency_ms", samples(s.disparity_latency_ms)},
      {"cloud_latency_ms", samples(s.cloud_latency_ms)},
      {"matching_time_ms", samples(s.matching_time_ms)},
      {"filter_time_ms", samples(s.filter_time_ms)},
      {"density", number(s.density)},
      {"has_ground_truth", s.has_ground_truth ? "true" : "false"},
      {"ground_truth_pixels", std::to_string(s.gt_pixels)},
      {"ground_truth_density", number(s.gt_density)},
      {"bad_pixel_rate", number(s.bad_pixel_rate)},
      {"mean_abs_error_px", number(s.mean_abs_error)},
      {"points", std::to_string(s.points)},
  };
}

}  // namespace

std::string toJson(const DemoSummary& s) {
  std::string json = "{\n";
  const auto f = fields(s);
  for (size_t i = 0; i < f.size(); ++i) {
    json += "  \"" + f[i].first + "\": " + f[i].second + (i + 1 < f.size() ? ",\n" : "\n");
  }
  return json + "}\n";
}

std::string toText(const DemoSummary& s) {
  std::string text;
  for (const auto& f : fields(s)) {
    std::string key = f.first + ":";
    key.resize(std::max<size_t>(key.size() + 1, 24), ' ');
    std::string value = f.second;
    value.erase(std::remove(value.begin(), value.end(), '"'), value.end());
    text += key + value + "\n";
  }
  text += "(bad_pixel_rate: |d - gt| > 1 px among valid pixels with known ground truth; "
          "density: valid / all pixels; latency: left/image_raw arrival to output arrival)\n";
  return text;
}

}  // namespace tools
}  // namespace embedded_stereo
