// What the FPGA tests share: a textured test pair and the plane-by-plane comparison of the
// FPGA backend's evidence with the CPU backend's (fpga_model_test, fpga_rtl_test); the frames
// and the status lookup of the fault tests (fpga_faults_test, fpga_untrusted_device_test); the
// CPU's answer to the compact mode and the comparison of disparities (fpga_compact_test,
// fpga_camera_stereo_test).
#pragma once

#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <random>
#include <string>

#include "../support/evidence_checks.h"
#include "../support/test_data.h"
#include "embedded_stereo/backends/cpu_backend.h"
#include "embedded_stereo/backends/stereo_backend.h"
#include "embedded_stereo/core/confidence_filter.h"
#include "embedded_stereo/core/matching_evidence.h"

namespace embedded_stereo {
namespace {

// Frame i of the fault tests: random texture shifted by 3 + i % 5 pixels.
inline void shiftedFrame(int i, cv::Mat* left, cv::Mat* right, int rows = 60, int cols = 96) {
  *left = testing_support::randomImage(rows, cols, CV_8UC1, 100 + i);
  *right = cv::Mat(left->size(), CV_8UC1, cv::Scalar(0));
  const int s = 3 + i % 5;
  (*left)(cv::Rect(s, 0, left->cols - s, left->rows)).copyTo((*right)(cv::Rect(0, 0, left->cols - s, left->rows)));
}

// The value of `key` in a backend's status ("?" if it has none).
inline std::string statusValue(const BackendStatus& status, const std::string& key) {
  for (const auto& kv : status.values)
    if (kv.first == key) return kv.second;
  return "?";
}

// A textured pair with a shift, a slanted band and noise, so that every rule (ties, second
// best, borders, right view) is exercised.
inline void makePair(int width, int height, int shift, unsigned seed, cv::Mat* left, cv::Mat* right) {
  *left = testing_support::randomImage(height, width, CV_8UC1, seed);
  cv::GaussianBlur(*left, *left, cv::Size(3, 3), 0.8);
  *right = cv::Mat(height, width, CV_8UC1);
  std::mt19937 rng(seed + 1);
  for (int y = 0; y < height; ++y) {
    const int s = shift + (y * 3) / std::max(height, 1);
    for (int x = 0; x < width; ++x) {
      const int xs = std::min(std::max(x + s, 0), width - 1);
      right->at<uint8_t>(y, x) = static_cast<uint8_t>(std::min(255, left->at<uint8_t>(y, xs) + int(rng() % 3)));
    }
  }
}

// The CPU's answer: the CPU backend's evidence through the confidence filter with `checks`,
// as a float disparity (NaN invalid).
inline cv::Mat cpuDisparity(const cv::Mat& left, const cv::Mat& right, const MatcherOptions& o, const ConfidenceOptions& checks) {
  CpuBackend cpu;
  EXPECT_TRUE(cpu.configure(o).ok());
  MatchingEvidence e;
  EXPECT_TRUE(cpu.compute(left, right, &e).ok());
  ConfidenceFilter filter;
  EXPECT_TRUE(filter.setOptions(checks).ok());
  cv::Mat disparity, confidence;
  ConfidenceStatistics stats;
  EXPECT_TRUE(filter.apply(e, &disparity, &confidence, &stats).ok());
  return disparity;
}

// Pixels whose values differ (NaN equals NaN); the first described in `first`.
inline int differences(const cv::Mat& a, const cv::Mat& b, std::string* first) {
  int n = 0;
  for (int y = 0; y < a.rows; ++y) {
    for (int x = 0; x < a.cols; ++x) {
      const float u = a.at<float>(y, x), v = b.at<float>(y, x);
      if ((std::isnan(u) && std::isnan(v)) || u == v) continue;
      if (n++ == 0) {
        *first = "(" + std::to_string(x) + ", " + std::to_string(y) + "): device " + std::to_string(u) + ", cpu " +
                 std::to_string(v);
      }
    }
  }
  return n;
}

// The FPGA backend's evidence against the CPU backend's, plane by plane.
using testing_support::expectSameEvidence;

}  // namespace
}  // namespace embedded_stereo
