// estimate_affine end to end through runEstimateAffine(): a misaligned Aloe pair (half size,
// written to a temporary folder) gives back the correction in a YAML that readAffineCorrection
// reads, with the report as comments; a yawed camera exits 3 with the file written; a
// low-texture Middlebury scene only rolled and shifted exits 0 (issue 18); bad arguments exit 2,
// bad input 1.
#include "embedded_stereo/tools/estimate_affine.h"

#include <fstream>
#include <sstream>

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "../core/rectification/affine_test_scenes.h"
#include "../support/test_data.h"
#include "embedded_stereo/core/rectification/affine_correction.h"
#include "embedded_stereo/tools/camera_info_yaml.h"
#include "embedded_stereo/tools/disparity_file.h"
#include "embedded_stereo/tools/stereo_bag.h"
#include "embedded_stereo/tools/stereo_match.h"
#include "tool_test_support.h"

namespace embedded_stereo {
namespace tools {
namespace {

using tool_testing::runTool;
using tool_testing::TemporaryFolder;
using tool_testing::ToolRun;

ToolRun estimateAffine(const std::vector<std::string>& arguments) {
  return runTool(&runEstimateAffine, "estimate_affine", arguments);
}

std::string readText(const std::string& path) {
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

class EstimateAffineTest : public ::testing::Test {
 protected:
  void SetUp() override {
    testing_support::GroundTruthScene aloe;
    if (!testing_support::loadAloeScene(&aloe)) GTEST_SKIP() << "opencv-doc's Aloe pair is absent";
    // Half size keeps the test quick; the ground truth halves with it.
    cv::resize(aloe.left, left_image_, cv::Size(), 0.5, 0.5, cv::INTER_AREA);
    cv::resize(aloe.right, right_image_, cv::Size(), 0.5, 0.5, cv::INTER_AREA);
    cv::Mat gt;
    cv::resize(aloe.gt, gt, left_image_.size(), 0, 0, cv::INTER_NEAREST);
    truth_.roll_degrees = 1.5;
    truth_.ty = 3.2;
    truth_.tx = -2.7;
    // raw(q) = right(F q): the correction `truth_` turns raw back into right.
    cv::Mat raw;
    cv::warpAffine(right_image_, raw, cv::Mat(affineForwardMatrix(truth_, right_image_.size())),
                   right_image_.size(), cv::INTER_CUBIC | cv::WARP_INVERSE_MAP);
    left_ = folder_.file("left.png");
    right_ = folder_.file("right.png");
    ASSERT_TRUE(cv::imwrite(left_, left_image_));
    ASSERT_TRUE(cv::imwrite(right_, raw));
    raw_ = raw;
    // The reference twice: 8-bit PNG in full-size pixels (x 2 at half size), and PFM.
    gt_png_ = folder_.file("gt.png");
    gt_pfm_ = folder_.file("gt.pfm");
    cv::Mat gt8;
    gt.convertTo(gt8, CV_8U);
    ASSERT_TRUE(cv::imwrite(gt_png_, gt8));
    cv::Mat gt_pixels = gt * 0.5;
    gt_pixels.setTo(std::numeric_limits<float>::infinity(), gt <= 0);
    ASSERT_TRUE(writeDisparityFile(gt_pfm_, gt_pixels).ok());
  }

  TemporaryFolder folder_{"estimate_affine_test"};
  cv::Mat left_image_, right_image_, raw_;
  AffineCorrection truth_;
  std::string left_, right_, gt_png_, gt_pfm_;
};

TEST_F(EstimateAffineTest, WritesTheCorrectionWithTheReportAsComments) {
  const std::string output = folder_.file("affine.yaml");
  const ToolRun run = estimateAffine({"--left", left_, "--right", right_, "--reference-disparity", gt_png_,
                                      "--reference-scale", "2", "--output", output});
  ASSERT_EQ(run.exit_code, kExitOk) << run.err << run.out;
  for (const char* expected : {"vertical misalignment before: median", "after:  median", "inliers",
                               "tx: from the reference disparity", "diagnosis: affine correction is sufficient",
                               "output: "}) {
    EXPECT_NE(run.out.find(expected), std::string::npos) << expected << " in\n" << run.out;
  }
  AffineCorrection c;
  const Status read = readAffineCorrection(output, &c);
  ASSERT_TRUE(read.ok()) << read.message();
  std::printf("half-size Aloe: roll %.4f ty %.3f tx %.3f (truth 1.5, 3.2, -2.7; the 8-bit ground "
              "truth's own offset goes into tx)\n", c.roll_degrees, c.ty, c.tx);
  EXPECT_NEAR(c.roll_degrees, truth_.roll_degrees, 0.05);
  EXPECT_NEAR(c.ty, truth_.ty, 0.2);
  EXPECT_NEAR(c.tx, truth_.tx, 0.3);  // the 8-bit ground truth's own offset included
  EXPECT_EQ(c.scale, 1.0);
  const std::string text = readText(output);
  EXPECT_EQ(text.rfind("# estimate_affine from 1 pair", 0), 0u) << text;
  EXPECT_NE(text.find("# vertical misalignment before"), std::string::npos) << text;
  EXPECT_NE(text.find("\nroll_degrees: "), std::string::npos) << text;

  // The same reference as PFM gives the same correction.
  const std::string pfm_output = folder_.file("affine_pfm.yaml");
  const ToolRun pfm = estimateAffine({"--left", left_, "--right", right_, "--reference-disparity", gt_pfm_,
                                      "--output", pfm_output});
  ASSERT_EQ(pfm.exit_code, kExitOk) << pfm.err;
  AffineCorrection p;
  ASSERT_TRUE(readAffineCorrection(pfm_output, &p).ok());
  EXPECT_EQ(p.tx, c.tx);
  EXPECT_EQ(p.roll_degrees, c.roll_degrees);

  // Without a reference tx stays 0, and the report says so.
  const ToolRun no_reference = estimateAffine({"--left", left_, "--right", right_, "--output", output});
  ASSERT_EQ(no_reference.exit_code, kExitOk) << no_reference.err;
  EXPECT_NE(no_reference.out.find("tx: 0, not estimated"), std::string::npos) << no_reference.out;
  ASSERT_TRUE(readAffineCorrection(output, &c).ok());
  EXPECT_EQ(c.tx, 0.0);
}

// Pairs from a bag as make_stereo_bag writes it (three frames of the misaligned pair): the same
// roll and ty as from the files; a bag without the topics is refused by name.
TEST_F(EstimateAffineTest, ReadsPairsFromABag) {
  StereoBagFrame frame;
  frame.left = left_image_;
  frame.right = raw_;
  const double f = left_image_.cols;
  frame.left_info = makeRectifiedCameraInfo(left_image_.cols, left_image_.rows, f, (left_image_.cols - 1) * 0.5,
                                            (left_image_.rows - 1) * 0.5, 0.0);
  frame.right_info = makeRectifiedCameraInfo(left_image_.cols, left_image_.rows, f, (left_image_.cols - 1) * 0.5,
                                             (left_image_.rows - 1) * 0.5, 0.1);
  frame.left_info.header.frame_id = "left_optical";
  frame.right_info.header.frame_id = "right_optical";
  StereoBagOptions options;
  options.path = folder_.file("pairs.bag");
  options.topic_namespace = "/rig";
  const std::vector<StereoBagFrame> frames(3, frame);
  ASSERT_TRUE(writeStereoBag(frames, options).ok());
  const std::string output = folder_.file("bag.yaml");
  const ToolRun run = estimateAffine({"--bag", options.path, "--namespace", "/rig", "--bag-pairs", "2",
                                      "--output", output});
  ASSERT_EQ(run.exit_code, kExitOk) << run.err << run.out;
  AffineCorrection c;
  ASSERT_TRUE(readAffineCorrection(output, &c).ok());
  EXPECT_NEAR(c.roll_degrees, truth_.roll_degrees, 0.05);
  EXPECT_NEAR(c.ty, truth_.ty, 0.2);
  const std::string text = readText(output);
  EXPECT_NE(text.find("# estimate_affine from 2 pairs"), std::string::npos) << text;
  EXPECT_NE(text.find("pairs.bag at 1600000000"), std::string::npos) << text;
  const ToolRun wrong_namespace = estimateAffine({"--bag", options.path, "--output", output});
  EXPECT_EQ(wrong_namespace.exit_code, kExitFailure);
  EXPECT_NE(wrong_namespace.err.find("/stereo/left/image_raw"), std::string::npos) << wrong_namespace.err;
  const ToolRun not_a_bag = estimateAffine({"--bag", left_, "--output", output});
  EXPECT_EQ(not_a_bag.exit_code, kExitFailure);
  EXPECT_NE(not_a_bag.err.find("cannot read bag"), std::string::npos) << not_a_bag.err;
}

TEST_F(EstimateAffineTest, AYawedCameraExits3AndStillWritesTheFile) {
  // The right camera turned 3 degrees about its vertical axis: K R K^-1.
  const double f = right_image_.cols, cx = (right_image_.cols - 1) * 0.5, cy = (right_image_.rows - 1) * 0.5;
  const double a = 3.0 * CV_PI / 180.0;
  const cv::Matx33d k(f, 0, cx, 0, f, cy, 0, 0, 1);
  const cv::Matx33d r(std::cos(a), 0, std::sin(a), 0, 1, 0, -std::sin(a), 0, std::cos(a));
  cv::Mat yawed;
  cv::warpPerspective(right_image_, yawed, cv::Mat(k * r * k.inv()), right_image_.size(), cv::INTER_CUBIC);
  const std::string yawed_right = folder_.file("yawed.png");
  ASSERT_TRUE(cv::imwrite(yawed_right, yawed));
  const std::string output = folder_.file("yawed.yaml");
  const ToolRun run = estimateAffine({"--left", left_, "--right", yawed_right, "--output", output});
  EXPECT_EQ(run.exit_code, kExitAffineInsufficient) << run.err << run.out;
  EXPECT_NE(run.err.find("calibrated"), std::string::npos) << run.err;
  EXPECT_NE(run.out.find("NOT sufficient"), std::string::npos) << run.out;
  AffineCorrection c;
  EXPECT_TRUE(readAffineCorrection(output, &c).ok());
  EXPECT_NE(readText(output).find("# diagnosis: affine correction is NOT sufficient"), std::string::npos);
}

// Issue 18: a Middlebury scene with large textureless areas (cones, its right two thirds
// blurred flat), the right view only rolled by -1 degree and shifted 4 px: the estimate is
// called sufficient (exit 0), and the report says what it measured against what.
TEST_F(EstimateAffineTest, ALowTextureSceneOnlyRolledAndShiftedExits0) {
  testing_support::GroundTruthScene cones;
  if (!testing_support::loadMiddleburyScene("cones", &cones)) {
    GTEST_SKIP() << "../shared/data/middlebury/cones is absent";
  }
  const affine_test::RectifiedPair flat = affine_test::flattenedPair(cones);
  AffineCorrection misalignment;
  misalignment.roll_degrees = -1.0;
  misalignment.ty = 4.0;
  const std::string left = folder_.file("flat_left.png"), right = folder_.file("flat_right.png");
  ASSERT_TRUE(cv::imwrite(left, flat.left));
  ASSERT_TRUE(cv::imwrite(right, affine_test::misalignedRight(flat.right, misalignment)));
  const std::string output = folder_.file("flat.yaml");
  const ToolRun run = estimateAffine({"--left", left, "--right", right, "--output", output});
  EXPECT_EQ(run.exit_code, kExitOk) << run.err << run.out;
  for (const char* expected : {"diagnosis: affine correction is sufficient", "0.40 px and 5.0 standard errors",
                               "pitch (y^2)", "yaw (x*y)", "standard error"}) {
    EXPECT_NE(run.out.find(expected), std::string::npos) << expected << " in\n" << run.out;
  }
  AffineCorrection c;
  ASSERT_TRUE(readAffineCorrection(output, &c).ok());
  EXPECT_NEAR(c.roll_degrees, -1.0, 0.1);
  EXPECT_NEAR(c.ty, 4.0, 0.2);
  // Stricter limits than the defaults are the user's to set: a tiny threshold and
  // significance call it insufficient (exit 3), the file written all the same.
  const ToolRun strict = estimateAffine({"--left", left, "--right", right, "--output", output,
                                         "--insufficiency-threshold", "0.01", "--insufficiency-significance",
                                         "0.1"});
  EXPECT_EQ(strict.exit_code, kExitAffineInsufficient) << strict.err << strict.out;
  EXPECT_NE(strict.err.find("0.01 px and 0.1 standard errors"), std::string::npos) << strict.err;
}

TEST_F(EstimateAffineTest, BadArgumentsExit2AndBadInputExits1) {
  const std::string output = folder_.file("out.yaml");
  const std::vector<std::vector<std::string>> bad_arguments = {
      {"--left", left_, "--right", right_},                                              // no --output
      {"--left", left_, "--output", output},                                             // no --right
      {"--left", left_, "--left", left_, "--right", right_, "--output", output},         // unpaired
      {"--left", left_, "--right", right_, "--output", output, "--features", "sift"},
      {"--left", left_, "--right", right_, "--output", output, "--max-features", "many"},
      {"--left", left_, "--right", right_, "--output", output, "--bogus"},
      {"--left", left_, "--right", right_, "--output", output, "--insufficiency-significance", "many"},
      {"--left", left_, "--right", right_, "--left", left_, "--right", right_, "--output", output,
       "--reference-disparity", gt_pfm_},                                                 // 1 for 2 pairs
      {"--left", left_, "--right", right_, "--output"},
  };
  for (const auto& arguments : bad_arguments) {
    const ToolRun run = estimateAffine(arguments);
    EXPECT_EQ(run.exit_code, kExitBadUsage) << arguments.back() << ": " << run.err;
    EXPECT_NE(run.err.find("usage: estimate_affine"), std::string::npos);
  }
  // Bad input: unreadable image, pairs of different sizes, too few matches, bad option value,
  // unwritable output.
  cv::Mat small;
  cv::resize(left_image_, small, cv::Size(), 0.5, 0.5);
  const std::string small_left = folder_.file("small.png");
  ASSERT_TRUE(cv::imwrite(small_left, small));
  const std::string flat = folder_.file("flat.png");
  ASSERT_TRUE(cv::imwrite(flat, cv::Mat(200, 300, CV_8UC1, cv::Scalar(90))));
  const struct {
    std::vector<std::string> arguments;
    const char* expected;
  } bad_input[] = {
      {{"--left", folder_.file("missing.png"), "--right", right_, "--output", output}, "missing.png"},
      {{"--left", small_left, "--right", right_, "--output", output}, "left is"},
      {{"--left", flat, "--right", flat, "--output", output}, "plausible matches"},
      {{"--left", left_, "--right", right_, "--output", output, "--max-features", "3"}, "max_features"},
      {{"--left", left_, "--right", right_, "--output", output, "--insufficiency-significance", "0"},
       "insufficiency_significance"},
      {{"--left", left_, "--right", right_, "--output", folder_.file("no/such/dir.yaml")}, "dir.yaml"},
  };
  for (const auto& k : bad_input) {
    const ToolRun run = estimateAffine(k.arguments);
    EXPECT_EQ(run.exit_code, kExitFailure) << k.expected << ": " << run.err;
    EXPECT_NE(run.err.find(k.expected), std::string::npos) << run.err;
  }
  const ToolRun help = estimateAffine({"--help"});
  EXPECT_EQ(help.exit_code, kExitOk);
  EXPECT_NE(help.out.find("Exit status"), std::string::npos);
}

}  // namespace
}  // namespace tools
}  // namespace embedded_stereo
