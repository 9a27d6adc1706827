#include "evaluation/evaluation_images.h"

#include <cmath>
#include <fstream>
#include <vector>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "embedded_stereo/core/evaluation/evaluation_input.h"

namespace embedded_stereo {
namespace tools {

cv::Mat disparityColourImage(const cv::Mat& disparity, double max_disparity) {
  cv::Mat scaled(disparity.size(), CV_8UC1);
  const double scale = max_disparity > 0 ? 255.0 / max_disparity : 1.0;
  for (int y = 0; y < disparity.rows; ++y) {
    const float* d = disparity.ptr<float>(y);
    uchar* s = scaled.ptr<uchar>(y);
    for (int x = 0; x < disparity.cols; ++x) {
      s[x] = std::isfinite(d[x]) ? cv::saturate_cast<uchar>(d[x] * scale) : 0;
    }
  }
  cv::Mat colour;
  cv::applyColorMap(scaled, colour, cv::COLORMAP_JET);
  for (int y = 0; y < disparity.rows; ++y) {
    const float* d = disparity.ptr<float>(y);
    cv::Vec3b* c = colour.ptr<cv::Vec3b>(y);
    for (int x = 0; x < disparity.cols; ++x) {
      if (!std::isfinite(d[x])) c[x] = cv::Vec3b(0, 0, 0);
    }
  }
  return colour;
}

cv::Mat errorColourImage(const cv::Mat& disparity, const cv::Mat& ground_truth) {
  cv::Mat image(disparity.size(), CV_8UC3, cv::Scalar(0, 0, 0));
  for (int y = 0; y < disparity.rows; ++y) {
    const float* d = disparity.ptr<float>(y);
    const float* g = ground_truth.ptr<float>(y);
    cv::Vec3b* c = image.ptr<cv::Vec3b>(y);
    for (int x = 0; x < disparity.cols; ++x) {
      if (!isKnownGroundTruth(g[x])) continue;
      if (!std::isfinite(d[x])) {
        c[x] = cv::Vec3b(255, 80, 0);
        continue;
      }
      const float e = std::abs(d[x] - g[x]);
      if (e < 1.0f) {
        const uchar v = static_cast<uchar>(60 + 100 * e);
        c[x] = cv::Vec3b(v, v, v);
      } else if (e < 2.0f) {
        c[x] = cv::Vec3b(0, 220, 255);
      } else {
        c[x] = cv::Vec3b(0, 0, cv::saturate_cast<uchar>(128 + 127 * std::min(1.0f, e / 8.0f)));
      }
    }
  }
  return image;
}

cv::Mat confidenceImage(const cv::Mat& confidence, const cv::Mat& filled) {
  cv::Mat image(confidence.size(), CV_8UC3);
  for (int y = 0; y < confidence.rows; ++y) {
    const float* c = confidence.ptr<float>(y);
    const uchar* f = filled.empty() ? nullptr : filled.ptr<uchar>(y);
    cv::Vec3b* o = image.ptr<cv::Vec3b>(y);
    for (int x = 0; x < confidence.cols; ++x) {
      if (f != nullptr && f[x] != 0) {
        o[x] = cv::Vec3b(200, 0, 160);
      } else {
        const uchar v = cv::saturate_cast<uchar>(std::isfinite(c[x]) ? 255.0f * c[x] : 0.0f);
        o[x] = cv::Vec3b(v, v, v);
      }
    }
  }
  return image;
}

Status writePointCloudPly(const std::string& path, const cv::Mat& disparity, const cv::Mat& colour,
                          double focal, double baseline) {
  if (disparity.type() != CV_32FC1 || colour.size() != disparity.size() || colour.depth() != CV_8U) {
    return Status::Error("PLY export needs a CV_32FC1 disparity and an 8-bit colour image of its size");
  }
  struct Point {
    float x, y, z;
    uchar r, g, b;
  };
  std::vector<Point> points;
  const double cx = 0.5 * (disparity.cols - 1), cy = 0.5 * (disparity.rows - 1);
  for (int y = 0; y < disparity.rows; ++y) {
    const float* d = disparity.ptr<float>(y);
    for (int x = 0; x < disparity.cols; ++x) {
      if (!(std::isfinite(d[x]) && d[x] > 0.0f)) continue;
      const double z = focal * baseline / d[x];
      Point p{static_cast<float>((x - cx) * z / focal), static_cast<float>((y - cy) * z / focal),
              static_cast<float>(z), 0, 0, 0};
      if (colour.channels() == 1) {
        p.r = p.g = p.b = colour.at<uchar>(y, x);
      } else {
        const cv::Vec3b c = colour.at<cv::Vec3b>(y, x);
        p.r = c[2];
        p.g = c[1];
        p.b = c[0];
      }
      points.push_back(p);
    }
  }
  std::ofstream out(path, std::ios::binary);
  out << "ply\nformat binary_little_endian 1.0\ncomment embedded_stereo evaluate: focal "
      << focal << " px, baseline " << baseline << "\nelement vertex " << points.size()
      << "\nproperty float x\nproperty float y\nproperty float z\nproperty uchar red\n"
         "property uchar green\nproperty uchar blue\nend_header\n";
  for (const Point& p : points) {
    out.write(reinterpret_cast<const char*>(&p.x), 12);
    out.write(reinterpret_cast<const char*>(&p.r), 3);
  }
  if (!out) return Status::Error("cannot write " + path);
  return Status::Ok();
}

Status writePng(const std::string& path, const cv::Mat& image) {
  try {
    if (cv::imwrite(path, image)) return Status::Ok();
  } catch (const cv::Exception& e) {
    return Status::Error("cannot write " + path + ": " + e.what());
  }
  return Status::Error("cannot write " + path);
}

}  // namespace tools
}  // namespace embedded_stereo
