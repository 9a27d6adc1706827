// When the affine estimate calls affine correction insufficient (issue 18), both directions:
//   - a rectified pair whose right view was only rolled (up to +-3 degrees) and shifted (up to
//     +-5 px) is never called insufficient: 26 such pairs from the Middlebury and outdoor scenes
//     of ../shared/data, Aloe, synthetic textures and low-texture scenes, among them the
//     issue's Middlebury-style scene with large textureless areas (roll -1 degree, 4 px down),
//     where the old rule (spread of the fitted residual surface over 1 px) said insufficient;
//   - a real relative pitch or yaw of 0.5 and 1 degree (the homography K R K^-1, focal length
//     = the image width) is, and so is the opencv-doc rig with its lens distortion.
// Each term of the residual surface is judged against its own standard error (see
// AffineEstimationOptions); the tests print every term's swing and standard error.
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "embedded_stereo/core/rectification/affine_estimation.h"
#include "affine_test_scenes.h"

namespace embedded_stereo {
namespace {

using affine_test::RectifiedPair;
using testing_support::GroundTruthScene;

std::string termsText(const AffineEstimate& e) {
  std::string text;
  for (const ResidualSurfaceTerm& t : e.position_terms) {
    char buffer[128];
    std::snprintf(buffer, sizeof(buffer), " %s %.3f+-%.3f (%.1f)%s", t.name.c_str(), t.swing, t.standard_error,
                  t.significance, t.counts ? "*" : "");
    text += buffer;
  }
  return text;
}

void printEstimate(const std::string& name, const AffineEstimate& e) {
  std::printf("%-44s roll %+.3f ty %+.2f, %4d inliers in %2d cells, after median %.2f p95 %.2f px, "
              "spread %.2f px | %s |%s\n",
              name.c_str(), e.correction.roll_degrees, e.correction.ty, e.inliers, e.surface_cells,
              e.after.median, e.after.p95, e.position_dependence, e.sufficient ? "sufficient" : "INSUFFICIENT",
              termsText(e).c_str());
}

const ResidualSurfaceTerm* findTerm(const AffineEstimate& e, const std::string& prefix) {
  for (const ResidualSurfaceTerm& t : e.position_terms) {
    if (t.name.rfind(prefix, 0) == 0) return &t;
  }
  return nullptr;
}

// The largest significance of a term that is also at least the threshold in pixels, over
// the estimates seen so far (what the sweep's verdicts rest on).
struct Extremes {
  double largest_counting_candidate = 0.0;  // standard errors
  std::string where;
  void see(const std::string& name, const AffineEstimate& e, const AffineEstimationOptions& o) {
    for (const ResidualSurfaceTerm& t : e.position_terms) {
      if (t.swing >= o.insufficiency_threshold && t.significance > largest_counting_candidate) {
        largest_counting_candidate = t.significance;
        where = name + " " + t.name;
      }
    }
  }
};

struct Warp {
  double roll_degrees, ty, tx;
};

// Rolls and shifts within +-3 degrees and +-5 px, the issue's own (-1 degree, 4 px down) first.
const Warp kWarps[] = {{-1.0, 4.0, 0.0}, {3.0, -5.0, 0.0}, {-3.0, 5.0, 0.0},
                       {2.0, 0.0, 5.0},  {0.0, -5.0, -5.0}, {1.5, 3.2, -2.7}};
constexpr int kWarpCount = sizeof(kWarps) / sizeof(kWarps[0]);

AffineCorrection correctionOf(const Warp& w) {
  AffineCorrection c;
  c.roll_degrees = w.roll_degrees;
  c.ty = w.ty;
  c.tx = w.tx;
  return c;
}

std::string warpName(const Warp& w) {
  char buffer[64];
  std::snprintf(buffer, sizeof(buffer), " roll %+.1f ty %+.1f tx %+.1f", w.roll_degrees, w.ty, w.tx);
  return buffer;
}

// Estimates the untouched pair and two warps of it; all must be sufficient. Returns the number
// of warped pairs estimated.
int checkRollAndShifts(const RectifiedPair& pair, int first_warp, Extremes* extremes) {
  SCOPED_TRACE(pair.name);
  const AffineEstimationOptions options;
  AffineEstimate untouched;
  Status s = estimateAffineCorrection({{pair.left, pair.right, cv::Mat()}}, options, &untouched);
  EXPECT_TRUE(s.ok()) << s.message();
  if (!s.ok()) return 0;
  printEstimate(pair.name + " untouched", untouched);
  EXPECT_TRUE(untouched.sufficient) << untouched.diagnosis;
  extremes->see(pair.name + " untouched", untouched, options);
  int warped = 0;
  for (const int k : {first_warp % kWarpCount, (first_warp + 3) % kWarpCount}) {
    const Warp& w = kWarps[k];
    SCOPED_TRACE(warpName(w));
    AffineEstimate e;
    s = estimateAffineCorrection(
        {{pair.left, affine_test::misalignedRight(pair.right, correctionOf(w)), cv::Mat()}}, options, &e);
    EXPECT_TRUE(s.ok()) << s.message();
    if (!s.ok()) continue;
    printEstimate(pair.name + warpName(w), e);
    ++warped;
    extremes->see(pair.name + warpName(w), e, options);
    EXPECT_TRUE(e.sufficient) << e.diagnosis;
    EXPECT_NE(e.diagnosis.find("affine correction is sufficient"), std::string::npos) << e.diagnosis;
    // The roll the warp put in is found (the shifts too: nothing else is there).
    EXPECT_NEAR(e.correction.roll_degrees, w.roll_degrees, 0.15);
    EXPECT_NEAR(e.correction.ty, w.ty, 0.5);
  }
  return warped;
}

TEST(AffineInsufficiencyTest, PureRollAndShiftIsNeverCalledInsufficient) {
  std::printf("terms: swing+-standard error (standard errors), * = counts (>= %.2f px and %.1f standard errors)\n",
              AffineEstimationOptions{}.insufficiency_threshold, AffineEstimationOptions{}.insufficiency_significance);
  Extremes extremes;
  int warped = 0, base = 0;
  // Synthetic: texture all over, and low texture in the left half only.
  warped += checkRollAndShifts(affine_test::syntheticTexturePair(), base++, &extremes);
  warped += checkRollAndShifts(affine_test::syntheticLowTexturePair(), base++, &extremes);
  GroundTruthScene aloe;
  if (testing_support::loadAloeScene(&aloe)) {
    warped += checkRollAndShifts(affine_test::halfSize("aloe half", aloe.left, aloe.right), base++, &extremes);
  } else {
    std::printf("opencv-doc's Aloe pair is absent: Aloe skipped\n");
  }
  if (testing_support::sharedDataDir().empty()) {
    GTEST_SKIP() << "../shared/data is absent: only the synthetic scenes (and Aloe) were checked, " << warped
                 << " warped pairs";
  }
  // venus and kitti2012_000000_10 are not among the bases: their own rows are not aligned
  // (untouched, venus leaves a yaw-like x*y term of 0.59 +- 0.03 px, kitti2012 one of 2.7 +-
  // 0.14 px, its top right 1.3 px off its left), so the rule rightly calls them insufficient
  // before any warp.
  for (const char* name : {"tsukuba", "teddy", "cones"}) {
    GroundTruthScene scene;
    ASSERT_TRUE(testing_support::loadMiddleburyScene(name, &scene)) << name;
    warped += checkRollAndShifts({scene.name, scene.left, scene.right}, base++, &extremes);
    if (scene.name != "tsukuba") {
      // The issue's scene: large textureless areas (the matches lie in the left third).
      warped += checkRollAndShifts(affine_test::flattenedPair(scene), base++, &extremes);
    }
  }
  for (const char* name : {"eth3d_playground_1l", "eth3d_terrains_1l", "eth3d_delivery_area_1l", "eth3d_forest_1s",
                           "kitti2015_000000_10"}) {
    RectifiedPair pair;
    ASSERT_TRUE(affine_test::loadOutdoorPair(name, &pair)) << name;
    warped += checkRollAndShifts(pair, base++, &extremes);
  }
  std::printf("%d warped pairs (and %d untouched): the largest significance of a term of at least %.2f px: %.1f "
              "standard errors (%s)\n",
              warped, base, AffineEstimationOptions{}.insufficiency_threshold, extremes.largest_counting_candidate,
              extremes.where.c_str());
  EXPECT_GE(warped, 20);
}

// The issue's case itself: a Middlebury scene with large textureless areas, the right view
// rolled by -1 degree and shifted 4 px down. The old statistic (the fitted surface's spread
// over the image, against 1 px) is far over 1 px there; the terms are not significant.
TEST(AffineInsufficiencyTest, TheIssuesLowTextureSceneIsSufficientAndSaysWhy) {
  GroundTruthScene cones;
  if (!testing_support::loadMiddleburyScene("cones", &cones)) {
    GTEST_SKIP() << "../shared/data/middlebury/cones is absent";
  }
  const RectifiedPair pair = affine_test::flattenedPair(cones);
  AffineEstimate e;
  const Status s = estimateAffineCorrection(
      {{pair.left, affine_test::misalignedRight(pair.right, correctionOf(kWarps[0])), cv::Mat()}},
      AffineEstimationOptions{}, &e);
  ASSERT_TRUE(s.ok()) << s.message();
  printEstimate(pair.name + warpName(kWarps[0]), e);
  std::printf("%s", affineEstimateReport(e).c_str());
  EXPECT_GT(e.position_dependence, 1.0);  // what the old rule called insufficient
  EXPECT_TRUE(e.sufficient) << e.diagnosis;
  EXPECT_LT(e.surface_cells, 32);  // the matches cover the image unevenly
  // The words say what was measured and against what.
  for (const char* expected : {"affine correction is sufficient", "0.40 px and 5.0 standard errors", "+- ",
                               "standard errors)"}) {
    EXPECT_NE(e.diagnosis.find(expected), std::string::npos) << expected << " in " << e.diagnosis;
  }
  const std::string report = affineEstimateReport(e);
  for (const char* expected : {"pitch (y^2)", "yaw (x*y)", "lens (x^2)", "standard error", "of 64 cells"}) {
    EXPECT_NE(report.find(expected), std::string::npos) << expected << " in\n" << report;
  }
}

// The smallest significance of the term that must count, over the estimates seen so far.
struct Smallest {
  double significance = INFINITY;  // standard errors
  std::string where;
};

struct Rotation {
  const char* name;  // the term that must count
  double yaw, pitch;  // degrees
};

// A relative yaw or pitch of the right camera, with or without a roll and shift on top.
void expectInsufficient(const RectifiedPair& pair, const Rotation& r, bool with_roll, Smallest* smallest) {
  const std::string name = pair.name + " " + r.name + " " + std::to_string(r.yaw + r.pitch).substr(0, 3) +
                           (with_roll ? " + roll -1 ty +4" : "");
  SCOPED_TRACE(name);
  cv::Mat right = affine_test::rotatedCameraRight(pair.right, r.yaw, r.pitch);
  if (with_roll) right = affine_test::misalignedRight(right, correctionOf(kWarps[0]));
  AffineEstimate e;
  const Status s = estimateAffineCorrection({{pair.left, right, cv::Mat()}}, AffineEstimationOptions{}, &e);
  ASSERT_TRUE(s.ok()) << s.message();
  printEstimate(name, e);
  EXPECT_FALSE(e.sufficient);
  const ResidualSurfaceTerm* term = findTerm(e, r.name);
  ASSERT_NE(term, nullptr);
  EXPECT_TRUE(term->counts) << term->name << " " << term->swing << " +- " << term->standard_error;
  EXPECT_NE(e.diagnosis.find("NOT sufficient"), std::string::npos) << e.diagnosis;
  EXPECT_NE(e.diagnosis.find(term->name), std::string::npos) << e.diagnosis;
  EXPECT_NE(e.diagnosis.find("calibrated"), std::string::npos) << e.diagnosis;
  if (term->significance < smallest->significance) {
    smallest->significance = term->significance;
    smallest->where = name;
  }
}

TEST(AffineInsufficiencyTest, HalfADegreeOfPitchOrYawIsCalledInsufficient) {
  std::vector<RectifiedPair> pairs = {affine_test::syntheticTexturePair(), affine_test::syntheticLowTexturePair()};
  GroundTruthScene scene;
  if (testing_support::loadAloeScene(&scene)) {
    pairs.push_back(affine_test::halfSize("aloe half", scene.left, scene.right));
  }
  for (const char* name : {"cones", "teddy"}) {
    if (testing_support::loadMiddleburyScene(name, &scene)) pairs.push_back({scene.name, scene.left, scene.right});
  }
  Smallest smallest;
  for (const RectifiedPair& pair : pairs) {
    for (const double degrees : {0.5, 1.0}) {
      for (const Rotation& r : {Rotation{"yaw", degrees, 0.0}, Rotation{"pitch", 0.0, degrees}}) {
        expectInsufficient(pair, r, false, &smallest);
        if (degrees == 0.5) expectInsufficient(pair, r, true, &smallest);
      }
    }
  }
  std::printf("the smallest significance of the pitch / yaw term: %.1f standard errors (%s)\n",
              smallest.significance, smallest.where.c_str());
  if (pairs.size() < 5) GTEST_SKIP() << "opencv-doc's Aloe or ../shared/data is absent: synthetic scenes only";
}

// The opencv-doc chessboard rig (13 pairs, 640 x 480): both lenses have strong barrel
// distortion (k1 about -0.27) around different centres.
TEST(AffineInsufficiencyTest, TheOpenCvRigsLensDistortionIsCalledInsufficient) {
  const std::string dir = testing_support::opencvDocDataDir();
  if (dir.empty()) GTEST_SKIP() << "opencv-doc's example data is absent";
  std::vector<AffineEstimationPair> pairs;
  for (int i = 1; i <= 14; ++i) {
    if (i == 10) continue;  // left10 / right10 are not shipped
    char left[32], right[32];
    std::snprintf(left, sizeof(left), "/left%02d.jpg", i);
    std::snprintf(right, sizeof(right), "/right%02d.jpg", i);
    AffineEstimationPair pair{cv::imread(dir + left, cv::IMREAD_GRAYSCALE),
                              cv::imread(dir + right, cv::IMREAD_GRAYSCALE), cv::Mat()};
    if (!pair.left.empty() && !pair.right.empty()) pairs.push_back(pair);
  }
  ASSERT_EQ(pairs.size(), 13u);
  AffineEstimate e;
  const Status s = estimateAffineCorrection(pairs, AffineEstimationOptions{}, &e);
  ASSERT_TRUE(s.ok()) << s.message();
  printEstimate("opencv-doc rig, 13 pairs", e);
  EXPECT_FALSE(e.sufficient);
  EXPECT_NE(e.diagnosis.find("NOT sufficient"), std::string::npos) << e.diagnosis;
  EXPECT_NE(e.diagnosis.find("calibrated"), std::string::npos) << e.diagnosis;
}

TEST(AffineInsufficiencyTest, TermsFollowTheOptions) {
  // A 1 degree pitch on the synthetic texture: stricter limits than the measured term turn
  // the verdict, each limit on its own.
  const RectifiedPair pair = affine_test::syntheticTexturePair();
  const cv::Mat right = affine_test::rotatedCameraRight(pair.right, 0.0, 1.0);
  AffineEstimationOptions options;
  AffineEstimate e;
  ASSERT_TRUE(estimateAffineCorrection({{pair.left, right, cv::Mat()}}, options, &e).ok());
  const ResidualSurfaceTerm* pitch = findTerm(e, "pitch");
  ASSERT_NE(pitch, nullptr);
  ASSERT_TRUE(pitch->counts);
  EXPECT_NEAR(pitch->significance, pitch->swing / pitch->standard_error, 1e-9);
  EXPECT_NEAR(pitch->swing, std::abs(e.residual_surface[5]), 1e-12);
  EXPECT_NEAR(pitch->standard_error, e.residual_surface_se[5], 1e-12);
  EXPECT_EQ(findTerm(e, "scale")->index, 2);  // judged without fit_scale
  options.insufficiency_threshold = pitch->swing * 2;
  AffineEstimate relaxed;
  ASSERT_TRUE(estimateAffineCorrection({{pair.left, right, cv::Mat()}}, options, &relaxed).ok());
  EXPECT_FALSE(findTerm(relaxed, "pitch")->counts);
  options = AffineEstimationOptions{};
  options.insufficiency_significance = pitch->significance * 2;
  ASSERT_TRUE(estimateAffineCorrection({{pair.left, right, cv::Mat()}}, options, &relaxed).ok());
  EXPECT_FALSE(findTerm(relaxed, "pitch")->counts);
  // With fit_scale the scale term is the fit's, not the surface's: not judged.
  options = AffineEstimationOptions{};
  options.fit_scale = true;
  ASSERT_TRUE(estimateAffineCorrection({{pair.left, right, cv::Mat()}}, options, &relaxed).ok());
  EXPECT_EQ(findTerm(relaxed, "scale"), nullptr);
  EXPECT_EQ(relaxed.position_terms.size(), 3u);
  // A limit that is no number is refused.
  options = AffineEstimationOptions{};
  options.insufficiency_significance = 0.0;
  const Status refused = estimateAffineCorrection({{pair.left, right, cv::Mat()}}, options, &relaxed);
  EXPECT_FALSE(refused.ok());
  EXPECT_NE(refused.message().find("insufficiency_significance"), std::string::npos) << refused.message();
}

}  // namespace
}  // namespace embedded_stereo
