// Affine self-calibration: on real rectified pairs (Aloe; cones and teddy from ../shared/data)
// whose right view was misaligned by a known correction's inverse, the estimate recovers the
// correction (roll within 0.05 degrees, ty and tx within 0.2 px); a camera with yaw or pitch is
// reported as insufficient (affine_insufficiency_test.cpp has the rule's sweep in both
// directions); bad input is refused with the reason.
//
// The pairs are rectified, but not perfectly, and their ground truth is not perfect either:
// the untouched pairs measure up to 0.03 degrees of roll, and on Aloe the features' disparities
// exceed the 8-bit ground truth by 0.2 px in the median. So the truth a misaligned pair is held
// to is the known correction composed with what the untouched pair measures (checked to be
// near the identity), i.e. the test asks the estimate to recover the misalignment it was given.
#include <cmath>
#include <cstdio>
#include <map>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include "embedded_stereo/core/rectification/affine_estimation.h"
#include "affine_test_scenes.h"

namespace embedded_stereo {
namespace {

using testing_support::GroundTruthScene;

constexpr double kRollTolerance = 0.05;  // degrees (issue 9)
constexpr double kShiftTolerance = 0.2;  // pixels (issue 9)

AffineCorrection rollAndShifts() {
  AffineCorrection c;
  c.roll_degrees = 1.5;
  c.ty = 3.2;
  c.tx = -2.7;
  return c;
}

cv::Matx33d homogeneous(const cv::Matx23d& m) {
  return {m(0, 0), m(0, 1), m(0, 2), m(1, 0), m(1, 1), m(1, 2), 0, 0, 1};
}

// The correction of `first` applied after `second` (both about the image centre).
AffineCorrection compose(const AffineCorrection& first, const AffineCorrection& second, const cv::Size& size) {
  const cv::Matx33d m = homogeneous(affineForwardMatrix(first, size)) * homogeneous(affineForwardMatrix(second, size));
  const cv::Point2d c = affineCentre(AffineCorrection{}, size);
  AffineCorrection result;
  result.roll_degrees = std::atan2(m(1, 0), m(0, 0)) * 180.0 / M_PI;
  result.scale = std::hypot(m(0, 0), m(1, 0));
  result.tx = m(0, 0) * c.x + m(0, 1) * c.y + m(0, 2) - c.x;
  result.ty = m(1, 0) * c.x + m(1, 1) * c.y + m(1, 2) - c.y;
  return result;
}

// What the untouched pair measures (with its ground truth as the reference), once per scene
// and option set; near the identity.
AffineCorrection ownCorrection(const GroundTruthScene& scene, const AffineEstimationOptions& options) {
  static std::map<std::string, AffineCorrection> cache;
  const std::string key = scene.name + "/" + options.features + (options.fit_scale ? "/scale" : "");
  const auto found = cache.find(key);
  if (found != cache.end()) return found->second;
  AffineEstimate e;
  const Status s = estimateAffineCorrection({{scene.left, scene.right, scene.gt}}, options, &e);
  EXPECT_TRUE(s.ok()) << s.message();
  std::printf("%-6s untouched: roll %+.4f deg, ty %+.3f px, tx %+.3f px, scale %.5f, position dependence %.3f px\n",
              key.c_str(), e.correction.roll_degrees, e.correction.ty, e.correction.tx, e.correction.scale,
              e.position_dependence);
  // Near the identity (twice the tolerances: this is what the pairs are, not the estimate's accuracy).
  EXPECT_LT(std::abs(e.correction.roll_degrees), 2 * kRollTolerance);
  EXPECT_LT(std::abs(e.correction.ty), 2 * kShiftTolerance);
  EXPECT_LT(std::abs(e.correction.tx), 2 * kShiftTolerance);
  EXPECT_LT(std::abs(e.correction.scale - 1.0), 1e-3);
  EXPECT_TRUE(e.sufficient) << e.diagnosis;
  cache[key] = e.correction;
  return e.correction;
}

AffineEstimationPair misalignedPair(const GroundTruthScene& scene, const AffineCorrection& c,
                                    bool with_reference) {
  AffineEstimationPair pair;
  pair.left = scene.left;
  pair.right = affine_test::misalignedRight(scene.right, c);
  if (with_reference) pair.reference_disparity = scene.gt;
  return pair;
}

void printEstimate(const std::string& name, const AffineCorrection& truth, const AffineEstimate& e) {
  std::printf("%-6s roll %+.4f (err %+.4f deg) ty %+.3f (err %+.3f) tx %+.3f (err %+.3f) scale %.5f "
              "(err %+.5f) | %d matches %d inliers, before median %.2f p95 %.2f, after median %.3f "
              "p95 %.3f px, position dependence %.3f px\n",
              name.c_str(), e.correction.roll_degrees, e.correction.roll_degrees - truth.roll_degrees,
              e.correction.ty, e.correction.ty - truth.ty, e.correction.tx, e.correction.tx - truth.tx,
              e.correction.scale, e.correction.scale - truth.scale, e.matches, e.inliers,
              e.before.median, e.before.p95, e.after.median, e.after.p95, e.position_dependence);
}

void expectRecovered(const AffineCorrection& truth, const AffineEstimate& e, bool tx_known) {
  EXPECT_NEAR(e.correction.roll_degrees, truth.roll_degrees, kRollTolerance);
  EXPECT_NEAR(e.correction.ty, truth.ty, kShiftTolerance);
  if (tx_known) {
    EXPECT_TRUE(e.tx_from_reference);
    EXPECT_GT(e.reference_points, 0);
    EXPECT_NEAR(e.correction.tx, truth.tx, kShiftTolerance);
  } else {
    EXPECT_FALSE(e.tx_from_reference);
    EXPECT_EQ(e.correction.tx, 0.0);
  }
  EXPECT_NEAR(e.correction.scale, truth.scale, 1e-3);
  EXPECT_TRUE(e.sufficient) << e.diagnosis;
  EXPECT_LT(e.after.median, 0.5);
  EXPECT_LT(e.after.p95, e.before.p95);
  EXPECT_GT(e.before.median, 2.0);  // the misalignment was there to begin with
  EXPECT_GE(e.inliers, kMinAffineMatches);
  EXPECT_LE(e.inliers, e.matches);
}

TEST(AffineEstimationTest, RecoversRollAndShiftsOnRealPairs) {
  const std::vector<GroundTruthScene> scenes = affine_test::rectifiedScenes();
  if (scenes.empty()) GTEST_SKIP() << "no rectified pair with ground truth available";
  const AffineCorrection truth = rollAndShifts();
  for (const GroundTruthScene& scene : scenes) {
    SCOPED_TRACE(scene.name);
    // Without the reference only on the last (smallest) scene: the fit is the same, tx is 0.
    for (const bool with_reference : {true, false}) {
      if (!with_reference && &scene != &scenes.back()) continue;
      AffineEstimate e;
      const Status s = estimateAffineCorrection({misalignedPair(scene, truth, with_reference)},
                                                AffineEstimationOptions{}, &e);
      ASSERT_TRUE(s.ok()) << s.message();
      const AffineCorrection expected =
          compose(ownCorrection(scene, AffineEstimationOptions{}), truth, scene.left.size());
      printEstimate(scene.name + (with_reference ? "" : "/notx"), expected, e);
      expectRecovered(expected, e, with_reference);
    }
  }
}

TEST(AffineEstimationTest, RecoversScaleWhenAskedTo) {
  const std::vector<GroundTruthScene> scenes = affine_test::rectifiedScenes();
  if (scenes.empty()) GTEST_SKIP() << "no rectified pair with ground truth available";
  AffineCorrection truth;
  truth.roll_degrees = -1.0;
  truth.ty = -2.1;
  truth.tx = 1.9;
  truth.scale = 1.01;
  AffineEstimationOptions options;
  options.fit_scale = true;
  for (const GroundTruthScene& scene : scenes) {
    SCOPED_TRACE(scene.name);
    AffineEstimate e;
    const Status s = estimateAffineCorrection({misalignedPair(scene, truth, true)}, options, &e);
    ASSERT_TRUE(s.ok()) << s.message();
    const AffineCorrection expected = compose(ownCorrection(scene, options), truth, scene.left.size());
    printEstimate(scene.name + "/scale", expected, e);
    expectRecovered(expected, e, true);
  }
}

TEST(AffineEstimationTest, AkazeRecoversRollAndShiftsToo) {
  // The smallest scene there is (AKAZE takes seconds on Aloe's 1.4 Mpixel).
  std::vector<GroundTruthScene> scenes = affine_test::rectifiedScenes();
  if (scenes.empty()) GTEST_SKIP() << "no rectified pair with ground truth available";
  const GroundTruthScene& scene = scenes.back();
  const AffineCorrection truth = rollAndShifts();
  AffineEstimationOptions options;
  options.features = "akaze";
  AffineEstimate e;
  const Status s = estimateAffineCorrection({misalignedPair(scene, truth, true)}, options, &e);
  ASSERT_TRUE(s.ok()) << s.message();
  const AffineCorrection expected = compose(ownCorrection(scene, options), truth, scene.left.size());
  printEstimate(scene.name + "/akaze", expected, e);
  expectRecovered(expected, e, true);
}

TEST(AffineEstimationTest, PoolsSeveralPairsAndIsDeterministic) {
  GroundTruthScene cones, teddy;
  if (!testing_support::loadMiddleburyScene("cones", &cones) ||
      !testing_support::loadMiddleburyScene("teddy", &teddy)) {
    GTEST_SKIP() << "../shared/data/middlebury cones and teddy are absent";
  }
  ASSERT_EQ(cones.left.size(), teddy.left.size());
  const AffineCorrection truth = rollAndShifts();
  // The reference disparity of one pair only: tx from that one.
  const std::vector<AffineEstimationPair> pairs = {misalignedPair(cones, truth, false),
                                                   misalignedPair(teddy, truth, true)};
  AffineEstimate first, second, cones_alone;
  ASSERT_TRUE(estimateAffineCorrection(pairs, AffineEstimationOptions{}, &first).ok());
  ASSERT_TRUE(estimateAffineCorrection(pairs, AffineEstimationOptions{}, &second).ok());
  ASSERT_TRUE(estimateAffineCorrection({pairs[0]}, AffineEstimationOptions{}, &cones_alone).ok());
  // Both pairs' own corrections are near the identity; tx comes from teddy's reference.
  const AffineCorrection cones_own = ownCorrection(cones, AffineEstimationOptions{});
  const AffineCorrection teddy_own = ownCorrection(teddy, AffineEstimationOptions{});
  AffineCorrection own;
  own.roll_degrees = 0.5 * (cones_own.roll_degrees + teddy_own.roll_degrees);
  own.ty = 0.5 * (cones_own.ty + teddy_own.ty);
  own.tx = teddy_own.tx;
  const AffineCorrection expected = compose(own, truth, cones.left.size());
  printEstimate("cones+teddy", expected, first);
  expectRecovered(expected, first, true);
  EXPECT_GT(first.matches, cones_alone.matches);
  EXPECT_EQ(first.correction.roll_degrees, second.correction.roll_degrees);
  EXPECT_EQ(first.correction.ty, second.correction.ty);
  EXPECT_EQ(first.correction.tx, second.correction.tx);
  EXPECT_EQ(first.inliers, second.inliers);
}

TEST(AffineEstimationTest, YawOrPitchIsReportedAsInsufficient) {
  const std::vector<GroundTruthScene> scenes = affine_test::rectifiedScenes();
  if (scenes.empty()) GTEST_SKIP() << "no rectified pair available";
  struct Case {
    const char* name;
    double yaw, pitch;
    const char* named;  // in the diagnosis
  };
  for (const GroundTruthScene& scene : scenes) {
    for (const Case& k : {Case{"yaw", 3.0, 0.0, "yaw"}, Case{"pitch", 0.0, 3.0, "pitch"}}) {
      SCOPED_TRACE(scene.name + " " + k.name);
      AffineEstimationPair pair;
      pair.left = scene.left;
      pair.right = affine_test::rotatedCameraRight(scene.right, k.yaw, k.pitch);
      AffineEstimate e;
      const Status s = estimateAffineCorrection({pair}, AffineEstimationOptions{}, &e);
      ASSERT_TRUE(s.ok()) << s.message();
      std::printf("%-6s %-5s position dependence %.3f px, roll %.3f ty %.3f, %d inliers: %s\n",
                  scene.name.c_str(), k.name, e.position_dependence, e.correction.roll_degrees,
                  e.correction.ty, e.inliers, e.diagnosis.c_str());
      EXPECT_FALSE(e.sufficient);
      EXPECT_GT(e.position_dependence, AffineEstimationOptions{}.insufficiency_threshold);
      bool named_term_counts = false;
      for (const ResidualSurfaceTerm& t : e.position_terms) {
        if (t.name.rfind(k.named, 0) == 0) named_term_counts = t.counts;
      }
      EXPECT_TRUE(named_term_counts) << e.diagnosis;
      EXPECT_NE(e.diagnosis.find("calibrated"), std::string::npos) << e.diagnosis;
      EXPECT_NE(e.diagnosis.find(k.named), std::string::npos) << e.diagnosis;
    }
  }
}

TEST(AffineEstimationTest, ReportStatesTheNumbersAndTheDiagnosis) {
  AffineEstimate e;
  e.matches = 812;
  e.inliers = 640;
  e.before = {4.25, 11.5, 640};
  e.after = {0.125, 0.5, 640};
  e.correction.roll_degrees = 1.5;
  e.surface_points = 600;
  e.surface_cells = 41;
  e.surface_sigma = 0.175;
  e.position_dependence = 0.5;
  ResidualSurfaceTerm pitch;
  pitch.name = "pitch (y^2)";
  pitch.swing = 0.25;
  pitch.standard_error = 0.125;
  pitch.significance = 2.0;
  ResidualSurfaceTerm yaw;
  yaw.name = "yaw (x*y)";
  yaw.swing = 1.5;
  yaw.standard_error = 0.25;
  yaw.significance = 6.0;
  yaw.counts = true;
  e.position_terms = {pitch, yaw};
  e.diagnosis = "affine correction is sufficient";
  const std::string report = affineEstimateReport(e);
  for (const char* expected : {"812 plausible", "640 inliers", "median 4.250 px, p95 11.500 px",
                               "median 0.125 px, p95 0.500 px", "roll 1.5000 deg", "tx: 0, not estimated",
                               "600 matches in 41 of 64 cells, 0.175 px RMS", "spread 0.500 px",
                               "pitch (y^2)  swing 0.250 px, standard error 0.125 px: 2.0 standard errors\n",
                               "yaw (x*y)    swing 1.500 px, standard error 0.250 px: 6.0 standard errors -> counts\n",
                               "diagnosis: affine correction is sufficient"}) {
    EXPECT_NE(report.find(expected), std::string::npos) << expected << " in\n" << report;
  }
}

TEST(AffineEstimationTest, VerticalMisalignmentOfGivenPoints) {
  const cv::Size size(101, 51);  // centre (50, 25)
  AffineCorrection c;
  c.ty = 2.0;
  const std::vector<cv::Point2f> left = {{10, 12}, {20, 22}, {30, 32}, {40, 42}};
  const std::vector<cv::Point2f> right = {{5, 10}, {15, 20}, {25, 30}, {35, 36}};
  const VerticalMisalignment none = verticalMisalignment(left, right, AffineCorrection{}, size);
  EXPECT_EQ(none.points, 4);
  EXPECT_DOUBLE_EQ(none.median, 2.0);
  const VerticalMisalignment corrected = verticalMisalignment(left, right, c, size);
  EXPECT_DOUBLE_EQ(corrected.median, 0.0);
  EXPECT_NEAR(corrected.p95, 0.85 * 4.0, 1e-9);  // residuals 0, 0, 0, 4: 95% of the way to 4
}

TEST(AffineEstimationTest, RefusesBadInputNamingTheProblem) {
  AffineEstimate e;
  const AffineEstimationOptions defaults;
  const auto message = [&](const std::vector<AffineEstimationPair>& pairs, const AffineEstimationOptions& o) {
    const Status s = estimateAffineCorrection(pairs, o, &e);
    EXPECT_FALSE(s.ok());
    return s.message();
  };
  const cv::Mat a = testing_support::randomImage(120, 160, CV_8UC1, 1);
  EXPECT_NE(message({}, defaults).find("no stereo pair"), std::string::npos);
  EXPECT_NE(message({{a, cv::Mat(), cv::Mat()}}, defaults).find("empty"), std::string::npos);
  const cv::Mat b = testing_support::randomImage(121, 160, CV_8UC1, 2);
  EXPECT_NE(message({{a, b, cv::Mat()}}, defaults).find("121"), std::string::npos);
  EXPECT_NE(message({{a, a, cv::Mat()}, {b, b, cv::Mat()}}, defaults).find("pair 2"), std::string::npos);
  EXPECT_NE(message({{a, a, cv::Mat(120, 160, CV_16UC1)}}, defaults).find("reference disparity"),
            std::string::npos);
  const cv::Mat float_image(120, 160, CV_32FC1, cv::Scalar(0));
  EXPECT_NE(message({{float_image, float_image, cv::Mat()}}, defaults).find("type"), std::string::npos);
  // A flat image has no features.
  const cv::Mat flat(120, 160, CV_8UC1, cv::Scalar(128));
  const std::string few = message({{flat, flat, cv::Mat()}}, defaults);
  EXPECT_NE(few.find("only 0 plausible matches"), std::string::npos) << few;
  EXPECT_NE(few.find("more pairs"), std::string::npos) << few;
  AffineEstimationOptions o;
  o.features = "sift";
  EXPECT_NE(message({{a, a, cv::Mat()}}, o).find("sift"), std::string::npos);
  o = defaults;
  o.ransac_threshold = 0;
  EXPECT_NE(message({{a, a, cv::Mat()}}, o).find("ransac_threshold"), std::string::npos);
  o = defaults;
  o.insufficiency_threshold = -1;
  EXPECT_NE(message({{a, a, cv::Mat()}}, o).find("insufficiency_threshold"), std::string::npos);
  o = defaults;
  o.max_features = 3;
  EXPECT_NE(message({{a, a, cv::Mat()}}, o).find("max_features"), std::string::npos);
  EXPECT_FALSE(estimateAffineCorrection({{a, a, cv::Mat()}}, defaults, nullptr).ok());
}

}  // namespace
}  // namespace embedded_stereo
