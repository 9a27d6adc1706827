// The real rig of Debian's opencv-doc (13 chessboard pairs, left01.jpg ... right14.jpg):
// calibrated by the core and by the stereo_calibrate command, the YAMLs accepted by the
// pipeline's checks, and the README's table of the corners' vertical residual kept: none,
// affine (estimated from image features), calibrated; calibrated also on held-out pairs.
#include "embedded_stereo/tools/stereo_calibrate.h"

#include <filesystem>

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>

#include "../support/test_data.h"
#include "embedded_stereo/tools/camera_info_yaml.h"
#include "embedded_stereo/tools/stereo_match.h"
#include "tool_test_support.h"

namespace embedded_stereo {
namespace tools {
namespace {

using tool_testing::runTool;
using tool_testing::TemporaryFolder;

// The pairs of opencv-doc's stereo_calib.xml (there is no pair 10).
const int kPairNumbers[] = {1, 2, 3, 4, 5, 6, 7, 8, 9, 11, 12, 13, 14};
constexpr double kSquareMetres = 0.025;  // left_intrinsics.yml's square_size

std::string rigDataDir() {
  const std::string dir = testing_support::opencvDocDataDir();
  if (dir.empty() || !std::filesystem::exists(dir + "/stereo_calib.xml") ||
      !std::filesystem::exists(dir + "/left01.jpg")) {
    return "";
  }
  return dir;
}

std::string pairFile(const std::string& side, int number) {
  char name[32];
  std::snprintf(name, sizeof name, "%s%02d.jpg", side.c_str(), number);
  return rigDataDir() + "/" + name;
}

// The rig's pairs and their calibration, computed once for all tests (corner finding is the
// slow part).
class OpenCvRigTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    if (rigDataDir().empty()) return;
    pairs_ = new std::vector<ChessboardPair>();
    for (int number : kPairNumbers) {
      ChessboardPair pair;
      pair.name = "pair " + std::to_string(number);
      pair.left = cv::imread(pairFile("left", number), cv::IMREAD_GRAYSCALE);
      pair.right = cv::imread(pairFile("right", number), cv::IMREAD_GRAYSCALE);
      pairs_->push_back(pair);
    }
    calibration_ = new StereoCalibration();
    ChessboardCalibrationOptions options;
    options.square_size = kSquareMetres;
    status_ = new Status(calibrateStereoFromChessboards(*pairs_, options, calibration_));
  }
  static void TearDownTestSuite() {
    delete pairs_;
    delete calibration_;
    delete status_;
    pairs_ = nullptr;
    calibration_ = nullptr;
    status_ = nullptr;
  }
  void SetUp() override {
    if (rigDataDir().empty()) GTEST_SKIP() << "opencv-doc example data (chessboard pairs) not installed";
    ASSERT_EQ(pairs_->size(), 13u);
    for (const ChessboardPair& pair : *pairs_) ASSERT_FALSE(pair.left.empty() || pair.right.empty());
    ASSERT_TRUE(status_->ok()) << status_->message();
  }

  static std::vector<ChessboardPair>* pairs_;
  static StereoCalibration* calibration_;
  static Status* status_;
};

std::vector<ChessboardPair>* OpenCvRigTest::pairs_ = nullptr;
StereoCalibration* OpenCvRigTest::calibration_ = nullptr;
Status* OpenCvRigTest::status_ = nullptr;

TEST_F(OpenCvRigTest, CalibratesEveryPairWithSubpixelResidual) {
  const StereoCalibration& c = *calibration_;
  EXPECT_EQ(c.views.size(), 13u);
  EXPECT_TRUE(c.skipped.empty());
  EXPECT_EQ(c.image_size, cv::Size(640, 480));
  EXPECT_LT(c.rms, 0.6);
  // The rig's cameras are about 8.3 cm apart (T mostly along -x).
  EXPECT_NEAR(c.baseline, 0.0835, 0.003);
  EXPECT_LT(c.translation.at<double>(0), 0.0);
  // Strong barrel distortion in both lenses.
  EXPECT_LT(c.left.D.at<double>(0), -0.2);
  EXPECT_LT(c.right.D.at<double>(0), -0.2);

  VerticalMisalignment calibrated;
  ASSERT_TRUE(rectifiedMisalignment(c.views, c, &calibrated).ok());
  EXPECT_EQ(calibrated.points, 13 * 54);
  EXPECT_LT(calibrated.median, 0.15);
  EXPECT_LT(calibrated.p95, 0.5);
}

TEST_F(OpenCvRigTest, HeldOutPairsStayAligned) {
  // Three folds: every third pair held out, the calibration made from the others.
  ChessboardCalibrationOptions options;
  options.square_size = kSquareMetres;
  for (size_t fold = 0; fold < 3; ++fold) {
    std::vector<ChessboardCorners> training, held_out;
    for (size_t i = 0; i < calibration_->views.size(); ++i) {
      (i % 3 == fold ? held_out : training).push_back(calibration_->views[i]);
    }
    StereoCalibration calibration;
    const Status s = calibrateStereoFromCorners(training, calibration_->image_size, options, &calibration);
    ASSERT_TRUE(s.ok()) << "fold " << fold << ": " << s.message();
    VerticalMisalignment residual;
    ASSERT_TRUE(rectifiedMisalignment(held_out, calibration, &residual).ok());
    EXPECT_EQ(residual.points, static_cast<int>(held_out.size()) * 54);
    EXPECT_LT(residual.median, 0.2) << "fold " << fold;
    EXPECT_LT(residual.p95, 0.7) << "fold " << fold;
    EXPECT_NEAR(calibration.baseline, calibration_->baseline, 0.01 * calibration_->baseline)
        << "fold " << fold;
  }
}

TEST_F(OpenCvRigTest, ResidualTableOrdersNoneAffineCalibrated) {
  RigResidualTable table;
  const Status s = measureRigResiduals(*pairs_, calibration_->views, *calibration_,
                                       stereoCalibrateAffineOptions(), &table);
  ASSERT_TRUE(s.ok()) << s.message();
  // The same statistic for every row: the affine code's with no correction = ours.
  std::vector<cv::Point2f> left, right;
  allCorners(calibration_->views, &left, &right);
  const VerticalMisalignment identity =
      verticalMisalignment(left, right, AffineCorrection(), calibration_->image_size);
  EXPECT_NEAR(identity.median, table.none.median, 1e-6);
  EXPECT_NEAR(identity.p95, table.none.p95, 1e-6);
  EXPECT_EQ(identity.points, table.none.points);

  // The raw rig is off by many rows; affine correction helps, calibration does best.
  EXPECT_GT(table.none.median, 5.0);
  EXPECT_LT(table.affine.median, 0.5 * table.none.median);
  EXPECT_LT(table.affine.p95, table.none.p95);
  EXPECT_LT(table.calibrated.median, table.affine.median);
  EXPECT_LT(table.calibrated.p95, table.affine.p95);
  EXPECT_GT(table.affine_estimate.inliers, 50);
  // This rig's lenses have strong barrel distortion (k1 about -0.27) and the cameras differ:
  // the residual left after the affine fit depends on the position in the image, and the
  // estimate says so, recommending calibrated mode.
  EXPECT_FALSE(table.affine_estimate.sufficient);
  EXPECT_GT(table.affine_estimate.position_dependence, 2.0);
  EXPECT_NE(table.affine_estimate.diagnosis.find("calibrated"), std::string::npos)
      << table.affine_estimate.diagnosis;
  const std::string text = rigResidualTableText(table);
  EXPECT_NE(text.find("| none (raw corners) |"), std::string::npos) << text;
  EXPECT_NE(text.find("| calibrated (K, D, R, P) |"), std::string::npos) << text;
}

TEST_F(OpenCvRigTest, SwappedCamerasAreRefused) {
  std::vector<ChessboardCorners> swapped = calibration_->views;
  for (ChessboardCorners& view : swapped) std::swap(view.left, view.right);
  StereoCalibration calibration;
  const Status s = calibrateStereoFromCorners(swapped, calibration_->image_size,
                                              ChessboardCalibrationOptions(), &calibration);
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.message().find("swapped"), std::string::npos) << s.message();
}

TEST_F(OpenCvRigTest, TooFewPairsAreRefused) {
  const std::vector<ChessboardCorners> two(calibration_->views.begin(), calibration_->views.begin() + 2);
  StereoCalibration calibration;
  const Status s = calibrateStereoFromCorners(two, calibration_->image_size,
                                              ChessboardCalibrationOptions(), &calibration);
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.message().find("at least 3"), std::string::npos) << s.message();
}

TEST_F(OpenCvRigTest, ViewWithoutTheBoardIsNamed) {
  ChessboardPair pair = pairs_->front();
  pair.left = cv::Mat::zeros(pair.left.size(), CV_8UC1);
  ChessboardCorners corners;
  bool found = true;
  std::string reason;
  ASSERT_TRUE(findChessboardPairCorners(pair, cv::Size(9, 6), &corners, &found, &reason).ok());
  EXPECT_FALSE(found);
  EXPECT_EQ(reason, "board not found in the left view");

  pair.left = cv::Mat::zeros(pair.left.size(), CV_16UC1);
  const Status s = findChessboardPairCorners(pair, cv::Size(9, 6), &corners, &found, &reason);
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.message().find("8-bit"), std::string::npos) << s.message();
}

// A camera of a calibration as read back from its camera_info.
CameraCalibration cameraFromInfo(const sensor_msgs::CameraInfo& info) {
  CameraCalibration camera;
  camera.K = cv::Mat(3, 3, CV_64F, const_cast<double*>(info.K.data())).clone();
  camera.D = cv::Mat(1, static_cast<int>(info.D.size()), CV_64F, const_cast<double*>(info.D.data())).clone();
  camera.R = cv::Mat(3, 3, CV_64F, const_cast<double*>(info.R.data())).clone();
  camera.P = cv::Mat(3, 4, CV_64F, const_cast<double*>(info.P.data())).clone();
  return camera;
}

TEST_F(OpenCvRigTest, WritesYamlsThePipelineAccepts) {
  const std::string dir = rigDataDir();
  TemporaryFolder folder("stereo_calibrate");
  const std::string output = folder.file("rig");
  const auto run = runTool(runStereoCalibrate, "stereo_calibrate",
                           {"--list", dir + "/stereo_calib.xml", "--board", "9x6", "--square",
                            "0.025", "--output-dir", output});
  ASSERT_EQ(run.exit_code, kExitOk) << run.err;
  EXPECT_NE(run.out.find("pairs: 13 of 13"), std::string::npos) << run.out;
  EXPECT_NE(run.out.find("| calibrated (K, D, R, P) |"), std::string::npos) << run.out;

  sensor_msgs::CameraInfo left, right;
  std::string left_name, right_name;
  Status s = loadCameraInfoYaml(output + "/left.yaml", &left, &left_name);
  ASSERT_TRUE(s.ok()) << s.message();
  s = loadCameraInfoYaml(output + "/right.yaml", &right, &right_name);
  ASSERT_TRUE(s.ok()) << s.message();
  EXPECT_EQ(left_name, "left");
  EXPECT_EQ(right_name, "right");
  EXPECT_EQ(left.width, 640u);
  EXPECT_EQ(left.height, 480u);
  EXPECT_EQ(left.distortion_model, "plumb_bob");
  ASSERT_EQ(right.D.size(), 5u);
  double baseline = 0.0;
  s = checkCalibratedPair(left, right, &baseline);
  ASSERT_TRUE(s.ok()) << s.message();
  EXPECT_NEAR(baseline, 0.0835, 0.003);
  // Rectified rows shared: same focal length and principal row for both cameras.
  EXPECT_DOUBLE_EQ(left.P[5], right.P[5]);
  EXPECT_DOUBLE_EQ(left.P[6], right.P[6]);
  EXPECT_EQ(right.P[7], 0.0);
  // What the files say rectifies the corners as well as the calibration in memory does.
  StereoCalibration from_files;
  from_files.image_size = cv::Size(640, 480);
  from_files.left = cameraFromInfo(left);
  from_files.right = cameraFromInfo(right);
  VerticalMisalignment in_memory, from_yaml;
  ASSERT_TRUE(rectifiedMisalignment(calibration_->views, *calibration_, &in_memory).ok());
  ASSERT_TRUE(rectifiedMisalignment(calibration_->views, from_files, &from_yaml).ok());
  EXPECT_NEAR(from_yaml.median, in_memory.median, 1e-3);
  EXPECT_NEAR(from_yaml.p95, in_memory.p95, 1e-3);
  EXPECT_LT(from_yaml.median, 0.15);
}

TEST(StereoCalibrateTest, BadArgumentsAndInputsFail) {
  const std::string dir = rigDataDir();
  TemporaryFolder folder("stereo_calibrate_bad");
  auto run = runTool(runStereoCalibrate, "stereo_calibrate", {});
  EXPECT_EQ(run.exit_code, kExitBadUsage);
  run = runTool(runStereoCalibrate, "stereo_calibrate",
                {"--left", "a.png", "--right", "b.png", "--output-dir", folder.file("x"), "--board", "9by6"});
  EXPECT_EQ(run.exit_code, kExitBadUsage);
  EXPECT_NE(run.err.find("--board"), std::string::npos) << run.err;
  run = runTool(runStereoCalibrate, "stereo_calibrate",
                {"--left", "a.png", "--right", "b.png", "--output-dir", folder.file("x"), "--alpha", "2"});
  EXPECT_EQ(run.exit_code, kExitBadUsage);
  EXPECT_NE(run.err.find("alpha"), std::string::npos) << run.err;
  run = runTool(runStereoCalibrate, "stereo_calibrate",
                {"--left", folder.file("missing.png"), "--right", folder.file("missing.png"),
                 "--output-dir", folder.file("x")});
  EXPECT_EQ(run.exit_code, kExitFailure);
  EXPECT_NE(run.err.find("cannot read image"), std::string::npos) << run.err;
  run = runTool(runStereoCalibrate, "stereo_calibrate",
                {"--list", folder.file("missing.xml"), "--output-dir", folder.file("x")});
  EXPECT_EQ(run.exit_code, kExitFailure);
  EXPECT_NE(run.err.find("cannot read image list"), std::string::npos) << run.err;
  if (dir.empty()) return;
  // Two pairs cannot calibrate a rig: exit 1 with the reason, and nothing written.
  run = runTool(runStereoCalibrate, "stereo_calibrate",
                {"--left", pairFile("left", 1), "--right", pairFile("right", 1), "--left",
                 pairFile("left", 3), "--right", pairFile("right", 3), "--output-dir", folder.file("x")});
  EXPECT_EQ(run.exit_code, kExitFailure);
  EXPECT_NE(run.err.find("at least 3"), std::string::npos) << run.err;
  EXPECT_FALSE(std::filesystem::exists(folder.file("x/left.yaml")));
}

}  // namespace
}  // namespace tools
}  // namespace embedded_stereo
