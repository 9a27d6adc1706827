// Plane-by-plane equality of matching evidence, shared by the bit-exactness tests (SadMatcher
// and CostVolumeMatcher against their references, the CPU backend across frames, the FPGA
// backend against the CPU backend).
#pragma once

#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <opencv2/core.hpp>

#include "embedded_stereo/core/matching_evidence.h"

namespace embedded_stereo {
namespace testing_support {

// Fails with the number of differing pixels and the first one.
inline void expectPlaneEqual(const cv::Mat& a, const cv::Mat& b, const char* name, const std::string& what) {
  ASSERT_EQ(a.size(), b.size()) << name;
  ASSERT_EQ(a.type(), b.type()) << name;
  cv::Mat diff;
  cv::compare(a, b, diff, cv::CMP_NE);
  const int n = cv::countNonZero(diff);
  if (n > 0) {
    std::vector<cv::Point> where;
    cv::findNonZero(diff, where);
    const cv::Point p = where.front();
    ADD_FAILURE() << name << " differs at " << n << " pixels, first (" << p.x << "," << p.y
                  << ") for " << what;
  }
}

// Every mandatory plane equal, and the same disparity range and subpixel mode.
inline void expectSameEvidence(const MatchingEvidence& got, const MatchingEvidence& ref, const std::string& what) {
  expectPlaneEqual(got.best_disparity, ref.best_disparity, "best_disparity", what);
  expectPlaneEqual(got.best_cost, ref.best_cost, "best_cost", what);
  expectPlaneEqual(got.second_disparity, ref.second_disparity, "second_disparity", what);
  expectPlaneEqual(got.second_cost, ref.second_cost, "second_cost", what);
  expectPlaneEqual(got.right_disparity, ref.right_disparity, "right_disparity", what);
  expectPlaneEqual(got.disparity, ref.disparity, "disparity", what);
  EXPECT_EQ(got.min_disparity, ref.min_disparity) << what;
  EXPECT_EQ(got.disparity_range, ref.disparity_range) << what;
  EXPECT_EQ(got.subpixel, ref.subpixel) << what;
}

}  // namespace testing_support
}  // namespace embedded_stereo
