// Textureless, discontinuity and occlusion regions (S&S 2002 definitions) on constructed
// scenes, and the masks of Tsukuba (thesis Table 6-1's area sizes).
#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>

#include "embedded_stereo/core/evaluation/difficulty_regions.h"
#include "embedded_stereo/core/evaluation/evaluation_scene.h"
#include "../../support/test_data.h"

namespace embedded_stereo {
namespace {

TEST(DifficultyRegions, TexturelessIsAwayFromEdges) {
  cv::Mat grey(20, 30, CV_8UC1, cv::Scalar(50));
  grey.colRange(10, 30).setTo(150);  // one vertical edge between x = 9 and 10
  cv::Mat region;
  computeTexturelessRegion(grey, 3, 4.0, &region);
  for (int x = 0; x < 30; ++x) {
    const bool textured = x >= 8 && x <= 10;  // the 3x3 box touches the gradient at x = 9
    EXPECT_EQ(region.at<uchar>(5, x), textured ? 0 : 255) << "x = " << x;
  }
  // A gentle ramp of 1 grey level per pixel is textureless (squared gradient 1 < 4).
  cv::Mat ramp(10, 40, CV_8UC1);
  for (int x = 0; x < 40; ++x) ramp.col(x).setTo(x);
  computeTexturelessRegion(ramp, 3, 4.0, &region);
  EXPECT_EQ(cv::countNonZero(region), 400);
}

TEST(DifficultyRegions, DiscontinuityIsTheJumpDilatedByTheBox) {
  cv::Mat gt(30, 30, CV_32FC1, cv::Scalar(5.0f));
  gt.colRange(15, 30).setTo(10.0f);  // jump between x = 14 and 15
  gt.colRange(0, 3).setTo(0.0f);     // unknown: not in any region
  cv::Mat region;
  computeDiscontinuityRegion(gt, 2.0, 9, &region);
  for (int x = 0; x < 30; ++x) {
    const bool near = x >= 10 && x <= 19;  // 14 and 15, +-4
    EXPECT_EQ(region.at<uchar>(12, x), near ? 255 : 0) << "x = " << x;
  }
  // A jump of exactly 2 px is not a discontinuity.
  gt.colRange(15, 30).setTo(7.0f);
  computeDiscontinuityRegion(gt, 2.0, 9, &region);
  EXPECT_EQ(cv::countNonZero(region), 0);
}

TEST(DifficultyRegions, OcclusionBesideAForegroundEdge) {
  // Background d = 2 left of x = 10, foreground d = 6 from x = 10: background pixels 6..9 land
  // on right columns 4..7, which the foreground (10..13 -> 4..7) hides; 0 and 1 leave the image.
  cv::Mat gt(3, 24, CV_32FC1, cv::Scalar(2.0f));
  gt.colRange(10, 24).setTo(6.0f);
  cv::Mat right_gt(3, 24, CV_32FC1, cv::Scalar(6.0f));
  right_gt.colRange(0, 4).setTo(2.0f);
  for (const cv::Mat& right : {cv::Mat(), right_gt}) {
    cv::Mat region;
    computeOccludedRegion(gt, right, 1.0, &region);
    for (int x = 0; x < 24; ++x) {
      const bool occluded = x <= 1 || (x >= 6 && x <= 9);
      EXPECT_EQ(region.at<uchar>(1, x), occluded ? 255 : 0)
          << "x = " << x << (right.empty() ? " (left gt only)" : " (with right gt)");
    }
  }
}

TEST(DifficultyRegions, TsukubaMasksGiveTheThesisAreas) {
  if (testing_support::sharedDataDir().empty()) {
    GTEST_SKIP() << "../shared/data absent: Tsukuba region sizes not checked";
  }
  EvaluationScene scene;
  ASSERT_TRUE(loadSceneFolder(testing_support::sharedDataDir() + "/middlebury/tsukuba", &scene).ok());
  cv::Mat grey;
  cv::cvtColor(scene.left, grey, cv::COLOR_BGR2GRAY);
  const DifficultyRegions r = makeDifficultyRegions(grey, scene.ground_truth, cv::Mat(),
                                                    scene.nonocc, scene.all, scene.disc, cv::Mat());
  EXPECT_EQ(cv::countNonZero(r.occluded), 2258);          // thesis Table 6-1: 2258
  EXPECT_NEAR(cv::countNonZero(r.discontinuities), 17008, 0.1 * 17008);
  // Computed from the data, the occlusions agree with the mask to within a few hundred pixels.
  cv::Mat computed;
  computeOccludedRegion(scene.ground_truth, cv::Mat(), 1.0, &computed);
  EXPECT_NEAR(cv::countNonZero(computed), 2258, 600);
}

}  // namespace
}  // namespace embedded_stereo
