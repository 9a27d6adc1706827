// The synthetic scene of the rostests is only worth its ground truth if the rendering obeys
// the rig geometry: these tests check depth and disparity analytically, that left pixels
// reappear in the right image at their (subpixel) disparity, that a brute-force SAD finds
// the truth, and that a verged rig keeps depth while shifting pixel disparity.
#include "../support/synthetic_scene.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <opencv2/imgproc.hpp>

namespace embedded_stereo {
namespace testing_support {
namespace {

class SyntheticSceneTest : public ::testing::Test {
 protected:
  void SetUp() override {
    ASSERT_TRUE(syntheticScenario("parallel", &rig_, &geometry_));
    pair_ = renderSyntheticScene(rig_, geometry_);
    mask_ = evaluationMask(pair_, kWindow, 0, 63);
  }
  static constexpr int kWindow = 9;
  SyntheticRig rig_;
  SyntheticSceneGeometry geometry_;
  SyntheticStereoPair pair_;
  cv::Mat mask_;
};

// Bilinear sample of an 8-bit grey image at a real column.
double sampleRow(const cv::Mat& grey, int v, double x) {
  const int x0 = static_cast<int>(std::floor(x));
  const double a = x - x0;
  return (1 - a) * grey.at<uchar>(v, x0) + a * grey.at<uchar>(v, x0 + 1);
}

TEST_F(SyntheticSceneTest, DepthAndDisparityFollowTheRigOnEverySurface) {
  const double fT = rig_.fx * rig_.baseline;
  int plane = 0, front = 0, side = 0;
  for (int v = 0; v < rig_.height; ++v) {
    for (int u = 0; u < rig_.width; ++u) {
      const auto s = static_cast<SceneSurface>(pair_.surface.at<uchar>(v, u));
      const float z = pair_.depth.at<float>(v, u);
      ASSERT_NE(s, SceneSurface::kNothing);
      if (s == SceneSurface::kPlane) {
        ++plane;
        ASSERT_FLOAT_EQ(z, geometry_.plane_depth);
      }
      if (s == SceneSurface::kBoxFront) {
        ++front;
        ASSERT_FLOAT_EQ(z, geometry_.box_depth);
      }
      if (s == SceneSurface::kBoxSide) {
        ++side;
        ASSERT_GT(z, geometry_.box_depth);
        ASSERT_LT(z, geometry_.plane_depth);
      }
      ASSERT_FLOAT_EQ(pair_.geometric_disparity.at<float>(v, u), fT / z);
      ASSERT_FLOAT_EQ(pair_.pixel_disparity.at<float>(v, u),
                      fT / z + (rig_.cx_left - rig_.cx_right));
    }
  }
  // The box front covers its projected rectangle: fx X / Z + cx for X in [x_min, x_max].
  const double u_lo = rig_.fx * geometry_.box_x_min / geometry_.box_depth + rig_.cx_left;
  const double u_hi = rig_.fx * geometry_.box_x_max / geometry_.box_depth + rig_.cx_left;
  const double v_lo = rig_.fx * geometry_.box_y_min / geometry_.box_depth + rig_.cy;
  const double v_hi = rig_.fx * geometry_.box_y_max / geometry_.box_depth + rig_.cy;
  EXPECT_NEAR(front,
              (std::floor(u_hi) - std::ceil(u_lo) + 1) * (std::floor(v_hi) - std::ceil(v_lo) + 1),
              1.0);
  EXPECT_GT(plane, front);
  EXPECT_GT(side, 0) << "the default box shows a slanted side face to the left camera";
}

// Mean absolute grey difference between each evaluated left pixel and the right image
// sampled (bilinearly) at x_l - d - shift.
double meanReprojectionError(const SyntheticStereoPair& pair, const cv::Mat& mask, double shift,
                             int* count) {
  cv::Mat left_grey, right_grey;
  cv::cvtColor(pair.left, left_grey, cv::COLOR_RGB2GRAY);
  cv::cvtColor(pair.right, right_grey, cv::COLOR_RGB2GRAY);
  double err = 0;
  int n = 0;
  for (int v = 0; v < mask.rows; ++v) {
    for (int u = 0; u < mask.cols; ++u) {
      if (!mask.at<uchar>(v, u)) continue;
      const double d = pair.pixel_disparity.at<float>(v, u);
      err += std::abs(left_grey.at<uchar>(v, u) - sampleRow(right_grey, v, u - d - shift));
      ++n;
    }
  }
  *count = n;
  return n ? err / n : 0.0;
}

TEST(SyntheticScene, LeftPixelsReappearInTheRightImageAtTheirSubpixelDisparity) {
  for (const char* scenario : {"parallel", "verged"}) {
    SCOPED_TRACE(scenario);
    SyntheticRig rig;
    SyntheticSceneGeometry geometry;
    ASSERT_TRUE(syntheticScenario(scenario, &rig, &geometry));
    const SyntheticStereoPair pair = renderSyntheticScene(rig, geometry);
    const cv::Mat mask = evaluationMask(pair, 9, 0, 80);
    // The disparities are not whole pixels, so this checks the subpixel geometry.
    ASSERT_GT(std::abs(pair.pixel_disparity.at<float>(5, 300) -
                       std::round(pair.pixel_disparity.at<float>(5, 300))),
              0.1);
    int n = 0;
    const double at_truth = meanReprojectionError(pair, mask, 0.0, &n);
    ASSERT_GT(n, rig.width * rig.height / 2) << "too few evaluated pixels";
    EXPECT_LT(at_truth, 1.5) << "about a grey level of bilinear resampling error expected";
    // The error is smallest exactly at the true disparity: scan shifts of 0.05 px.
    double best_shift = 1.0, best_error = 1e9;
    for (int step = -6; step <= 6; ++step) {
      const double e = meanReprojectionError(pair, mask, 0.05 * step, &n);
      if (e < best_error) best_error = e, best_shift = 0.05 * step;
    }
    EXPECT_EQ(best_shift, 0.0);
    EXPECT_GT(meanReprojectionError(pair, mask, 0.25, &n), 2 * at_truth);
    EXPECT_GT(meanReprojectionError(pair, mask, -0.25, &n), 2 * at_truth);
  }
}

TEST_F(SyntheticSceneTest, BruteForceSadFindsTheTrueDisparity) {
  cv::Mat left_grey, right_grey;
  cv::cvtColor(pair_.left, left_grey, cv::COLOR_RGB2GRAY);
  cv::cvtColor(pair_.right, right_grey, cv::COLOR_RGB2GRAY);
  const int r = kWindow / 2;
  int n = 0, within_half = 0;
  for (int v = r; v < rig_.height - r; v += 3) {
    for (int u = r; u < rig_.width - r; u += 3) {
      if (!mask_.at<uchar>(v, u)) continue;
      int best_d = -1, best_cost = 1 << 30;
      for (int d = 0; d <= 63 && u - d - r >= 0; ++d) {
        int cost = 0;
        for (int dy = -r; dy <= r; ++dy)
          for (int dx = -r; dx <= r; ++dx)
            cost += std::abs(left_grey.at<uchar>(v + dy, u + dx) -
                             right_grey.at<uchar>(v + dy, u + dx - d));
        if (cost < best_cost) best_cost = cost, best_d = d;
      }
      ++n;
      within_half += std::abs(best_d - pair_.pixel_disparity.at<float>(v, u)) <= 0.5f + 1e-4f;
    }
  }
  ASSERT_GT(n, 1000);
  EXPECT_GE(within_half, 0.99 * n) << within_half << " of " << n;
}

TEST_F(SyntheticSceneTest, VergedRigKeepsDepthAndShiftsPixelDisparityByTheOffset) {
  SyntheticRig verged;
  SyntheticSceneGeometry geometry;
  ASSERT_TRUE(syntheticScenario("verged", &verged, &geometry));
  const double offset = verged.cx_left - verged.cx_right;
  ASSERT_NE(offset, 0.0);
  const SyntheticStereoPair v_pair = renderSyntheticScene(verged, geometry);
  EXPECT_EQ(cv::norm(v_pair.left, pair_.left, cv::NORM_INF), 0.0);
  EXPECT_EQ(cv::norm(v_pair.depth, pair_.depth, cv::NORM_INF), 0.0);
  EXPECT_EQ(cv::norm(v_pair.geometric_disparity, pair_.geometric_disparity, cv::NORM_INF), 0.0);
  cv::Mat shift = v_pair.pixel_disparity - pair_.pixel_disparity - offset;
  EXPECT_LT(cv::norm(shift, cv::NORM_INF), 1e-4);
  EXPECT_GT(cv::norm(v_pair.right, pair_.right, cv::NORM_L1), 0.0) << "the right view moved";
}

TEST_F(SyntheticSceneTest, CalibrationProjectsScenePointsToTheirRenderedPixels) {
  const PinholeCalibration left = leftCalibration(rig_), right = rightCalibration(rig_);
  EXPECT_EQ(left.width, rig_.width);
  EXPECT_EQ(right.height, rig_.height);
  EXPECT_DOUBLE_EQ(right.P[3], -rig_.fx * rig_.baseline);
  EXPECT_DOUBLE_EQ(left.P[3], 0.0);
  for (const PinholeCalibration* c : {&left, &right}) {
    for (double d : c->D) EXPECT_EQ(d, 0.0);
    EXPECT_EQ(c->R[0] * c->R[4] * c->R[8], 1.0);
    EXPECT_EQ(c->K[0], c->P[0]);
    EXPECT_EQ(c->K[2], c->P[2]);
  }
  // A left pixel's point, projected with both P matrices, lands at x_l and x_l - d.
  const int u = 200, v = 60;
  const double z = pair_.depth.at<float>(v, u);
  const double X = (u - rig_.cx_left) * z / rig_.fx, Y = (v - rig_.cy) * z / rig_.fx;
  auto project = [&](const PinholeCalibration& c, double* pu, double* pv) {
    const double w = c.P[8] * X + c.P[9] * Y + c.P[10] * z + c.P[11];
    *pu = (c.P[0] * X + c.P[1] * Y + c.P[2] * z + c.P[3]) / w;
    *pv = (c.P[4] * X + c.P[5] * Y + c.P[6] * z + c.P[7]) / w;
  };
  double ul, vl, ur, vr;
  project(left, &ul, &vl);
  project(right, &ur, &vr);
  EXPECT_NEAR(ul, u, 1e-9);
  EXPECT_NEAR(vl, v, 1e-9);
  EXPECT_NEAR(vr, v, 1e-9);
  EXPECT_NEAR(ul - ur, pair_.pixel_disparity.at<float>(v, u), 1e-4);
}

TEST_F(SyntheticSceneTest, EvaluationMaskExcludesOcclusionsEdgesAndSlantedFaces) {
  const int r = kWindow / 2;
  int occluded = 0;
  for (int v = 0; v < rig_.height; ++v) {
    for (int u = 0; u < rig_.width; ++u) {
      const bool in = mask_.at<uchar>(v, u) != 0;
      occluded += pair_.visible_in_right.at<uchar>(v, u) == 0;
      if (!in) continue;
      ASSERT_TRUE(u >= r && v >= r && u < rig_.width - r && v < rig_.height - r);
      ASSERT_NE(pair_.surface.at<uchar>(v, u), static_cast<uchar>(SceneSurface::kBoxSide));
      ASSERT_GE(u - pair_.pixel_disparity.at<float>(v, u) - r, 0.0);
      ASSERT_TRUE(pair_.visible_in_right.at<uchar>(v, u));
    }
  }
  // The left border (x < d) and the strip left of the box are not seen by the right camera.
  EXPECT_GT(occluded, rig_.height * 20);
  const cv::Mat box_front = pair_.surface == static_cast<uchar>(SceneSurface::kBoxFront);
  EXPECT_GT(cv::countNonZero(mask_ & box_front), 5000);
  EXPECT_GT(cv::countNonZero(mask_ & ~box_front), 20000);
}

TEST(SyntheticScenario, UnknownNameIsRefused) {
  SyntheticRig rig;
  SyntheticSceneGeometry g;
  EXPECT_FALSE(syntheticScenario("tilted", &rig, &g));
}

}  // namespace
}  // namespace testing_support
}  // namespace embedded_stereo
