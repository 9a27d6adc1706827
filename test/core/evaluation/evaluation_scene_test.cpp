// Loading scenes from scene.yaml folders and from separate files, and the errors on bad input.
#include <cstdio>
#include <fstream>
#include <string>

#include <gtest/gtest.h>

#include <opencv2/imgcodecs.hpp>

#include "../../support/test_data.h"
#include "embedded_stereo/core/evaluation/evaluation_input.h"
#include "embedded_stereo/core/evaluation/evaluation_scene.h"

namespace embedded_stereo {
namespace {

std::string makeTempDir() {
  char pattern[] = "/tmp/evaluation_scene_testXXXXXX";
  const char* dir = mkdtemp(pattern);
  return dir == nullptr ? std::string() : std::string(dir);
}

TEST(EvaluationScene, LoadsAFolderWithScaleAndMasks) {
  const std::string dir = makeTempDir();
  ASSERT_FALSE(dir.empty());
  cv::Mat left(6, 8, CV_8UC1, cv::Scalar(10)), right(6, 8, CV_8UC1, cv::Scalar(20));
  cv::Mat gt(6, 8, CV_8UC1, cv::Scalar(12));  // 12 / 4 = 3 px
  gt.at<uchar>(0, 0) = 0;                     // unknown
  cv::Mat nonocc(6, 8, CV_8UC1, cv::Scalar(255));
  ASSERT_TRUE(cv::imwrite(dir + "/l.png", left) && cv::imwrite(dir + "/r.png", right) &&
              cv::imwrite(dir + "/gt.png", gt) && cv::imwrite(dir + "/nonocc.png", nonocc));
  std::ofstream(dir + "/scene.yaml") << "name: tiny\nleft: l.png\nright: r.png\ngt_left: gt.png\n"
                                        "gt_scale: 4\nmasks:\n  nonocc: nonocc.png\n";
  EvaluationScene s;
  const Status st = loadSceneFolder(dir, &s);
  ASSERT_TRUE(st.ok()) << st.message();
  EXPECT_EQ(s.name, "tiny");
  EXPECT_FLOAT_EQ(s.ground_truth.at<float>(2, 3), 3.0f);
  EXPECT_FALSE(isKnownGroundTruth(s.ground_truth.at<float>(0, 0)));
  EXPECT_DOUBLE_EQ(s.max_disparity, 3.0);
  EXPECT_FALSE(s.nonocc.empty());
  EXPECT_TRUE(s.disc.empty());

  EvaluationScene pair;
  ASSERT_TRUE(loadScenePair(dir + "/l.png", dir + "/r.png", dir + "/gt.png", 4.0, &pair).ok());
  EXPECT_EQ(pair.name, "l");
  EXPECT_FALSE(loadScenePair(dir + "/l.png", dir + "/r.png", dir + "/gt.png", 0.0, &pair).ok());

  // A missing key and a missing file are named in the error.
  std::ofstream(dir + "/scene.yaml") << "left: l.png\nright: r.png\ngt_scale: 4\n";
  Status bad = loadSceneFolder(dir, &s);
  EXPECT_NE(bad.message().find("gt_left"), std::string::npos) << bad.message();
  std::ofstream(dir + "/scene.yaml") << "left: l.png\nright: nope.png\ngt_left: gt.png\ngt_scale: 4\n";
  bad = loadSceneFolder(dir, &s);
  EXPECT_NE(bad.message().find("nope.png"), std::string::npos) << bad.message();
  EXPECT_FALSE(loadSceneFolder(dir + "/absent", &s).ok());
  for (const char* f : {"l.png", "r.png", "gt.png", "nonocc.png", "scene.yaml"}) {
    std::remove((dir + "/" + f).c_str());
  }
  std::remove(dir.c_str());
}

TEST(EvaluationScene, LoadsTsukuba) {
  if (testing_support::sharedDataDir().empty()) GTEST_SKIP() << "../shared/data absent";
  EvaluationScene s;
  const Status st = loadSceneFolder(testing_support::sharedDataDir() + "/middlebury/tsukuba", &s);
  ASSERT_TRUE(st.ok()) << st.message();
  EXPECT_EQ(s.left.size(), cv::Size(384, 288));
  EXPECT_EQ(cv::countNonZero(knownGroundTruthMask(s.ground_truth)), 87696);  // thesis's count
  EXPECT_DOUBLE_EQ(s.max_disparity, 14.0);
}

}  // namespace
}  // namespace embedded_stereo
