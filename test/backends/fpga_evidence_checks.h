// What the FPGA tests share: a textured test pair and the plane-by-plane comparison of the
// FPGA backend's evidence with the CPU backend's (fpga_model_test, fpga_rtl_test).
#pragma once

#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <random>
#include <string>
#include <utility>

#include "../support/test_data.h"
#include "embedded_stereo/core/matching_evidence.h"

namespace embedded_stereo {
namespace {

// A textured pair with a shift, a slanted band and noise, so that every rule (ties, second
// best, borders, right view) is exercised.
void makePair(int width, int height, int shift, unsigned seed, cv::Mat* left, cv::Mat* right) {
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

void expectSameEvidence(const MatchingEvidence& fpga, const MatchingEvidence& cpu, const std::string& what) {
  const std::pair<const char*, std::pair<const cv::Mat*, const cv::Mat*>> planes[] = {
      {"disparity", {&fpga.disparity, &cpu.disparity}},
      {"best_disparity", {&fpga.best_disparity, &cpu.best_disparity}},
      {"best_cost", {&fpga.best_cost, &cpu.best_cost}},
      {"second_disparity", {&fpga.second_disparity, &cpu.second_disparity}},
      {"second_cost", {&fpga.second_cost, &cpu.second_cost}},
      {"right_disparity", {&fpga.right_disparity, &cpu.right_disparity}}};
  for (const auto& p : planes) {
    const cv::Mat& a = *p.second.first;
    const cv::Mat& b = *p.second.second;
    ASSERT_EQ(a.size(), b.size()) << what << ": " << p.first;
    ASSERT_EQ(a.type(), b.type()) << what << ": " << p.first;
    cv::Mat differ;
    cv::compare(a, b, differ, cv::CMP_NE);
    const int n = cv::countNonZero(differ);
    if (n > 0) {
      cv::Point at;
      cv::minMaxLoc(differ, nullptr, nullptr, nullptr, &at);
      ADD_FAILURE() << what << ": " << p.first << " differs at " << n << " pixels, first at " << at;
    }
  }
  EXPECT_EQ(fpga.min_disparity, cpu.min_disparity);
  EXPECT_EQ(fpga.disparity_range, cpu.disparity_range);
  EXPECT_EQ(fpga.subpixel, cpu.subpixel);
}

}  // namespace
}  // namespace embedded_stereo
