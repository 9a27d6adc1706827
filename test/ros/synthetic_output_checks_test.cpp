// The checks of the synthetic rostest (test/rostest/synthetic_output_checks.h) must accept
// perfect outputs and catch the mistakes they exist for: a disparity without the
// principal-point offset removed, depth that is not f T / d, depth where the disparity is
// invalid, points off the left pixel's ray, a wrong frame_id or valid_window.
#include <opencv2/imgproc.hpp>

#include "../rostest/synthetic_output_checks.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>

namespace embedded_stereo {
namespace testing_support {
namespace {

const char* const kFrame = "synthetic_left_optical";

void fillFloatImage(const cv::Mat& m, sensor_msgs::Image* image) {
  image->encoding = "32FC1";
  image->width = m.cols;
  image->height = m.rows;
  image->step = m.cols * 4;
  image->data.resize(static_cast<size_t>(image->step) * m.rows);
  for (int r = 0; r < m.rows; ++r)
    std::memcpy(&image->data[r * image->step], m.ptr(r), image->step);
}

class SyntheticOutputChecksTest : public ::testing::Test {
 protected:
  void SetUp() override {
    ASSERT_TRUE(syntheticScenario("verged", &rig_, &geometry_));
    truth_ = renderSyntheticScene(rig_, geometry_);
    mask_ = evaluationMask(truth_, 9, 16, 63);
    disparity_.header.frame_id = kFrame;
    disparity_.f = static_cast<float>(rig_.fx);
    disparity_.T = static_cast<float>(rig_.baseline);
    disparity_.delta_d = 1.0f / 16;
    disparity_.min_disparity = static_cast<float>(16 - (rig_.cx_left - rig_.cx_right));
    disparity_.max_disparity = static_cast<float>(63 - (rig_.cx_left - rig_.cx_right));
    setDisparity(truth_.geometric_disparity);
    depth_.header.frame_id = kFrame;
    fillFloatImage(truth_.depth, &depth_);
    makeCloud(rig_.cx_left);
  }

  // Disparity image with its valid_window as the bounding box of the finite pixels.
  void setDisparity(const cv::Mat& d) {
    fillFloatImage(d, &disparity_.image);
    cv::Mat finite = (d == d);
    const cv::Rect box = cv::boundingRect(finite);
    disparity_.valid_window.x_offset = box.x;
    disparity_.valid_window.y_offset = box.y;
    disparity_.valid_window.width = box.width;
    disparity_.valid_window.height = box.height;
  }

  // Organized x, y, z, rgb cloud of the true depth, with the given principal point column.
  void makeCloud(double cx) {
    cloud_.header.frame_id = kFrame;
    cloud_.width = rig_.width;
    cloud_.height = rig_.height;
    cloud_.point_step = 16;
    cloud_.row_step = cloud_.point_step * cloud_.width;
    const char* names[4] = {"x", "y", "z", "rgb"};
    cloud_.fields.resize(4);
    for (int k = 0; k < 4; ++k) {
      cloud_.fields[k].name = names[k];
      cloud_.fields[k].offset = 4 * k;
      cloud_.fields[k].datatype = sensor_msgs::PointField::FLOAT32;
      cloud_.fields[k].count = 1;
    }
    cloud_.data.resize(static_cast<size_t>(cloud_.row_step) * cloud_.height);
    for (int v = 0; v < rig_.height; ++v) {
      for (int u = 0; u < rig_.width; ++u) {
        const float z = truth_.depth.at<float>(v, u);
        const cv::Vec3b c = truth_.left.at<cv::Vec3b>(v, u);
        const uint32_t packed = (uint32_t(c[0]) << 16) | (uint32_t(c[1]) << 8) | c[2];
        float p[4] = {static_cast<float>((u - cx) * z / rig_.fx),
                      static_cast<float>((v - rig_.cy) * z / rig_.fx), z, 0.0f};
        std::memcpy(&p[3], &packed, 4);
        std::memcpy(&cloud_.data[v * cloud_.row_step + u * cloud_.point_step], p, 16);
      }
    }
  }

  SyntheticRig rig_;
  SyntheticSceneGeometry geometry_;
  SyntheticStereoPair truth_;
  cv::Mat mask_;
  stereo_msgs::DisparityImage disparity_;
  sensor_msgs::Image depth_;
  sensor_msgs::PointCloud2 cloud_;
};

TEST_F(SyntheticOutputChecksTest, PerfectOutputsPass) {
  const DisparityFigures d = checkDisparity(disparity_, truth_, mask_, rig_, kFrame);
  EXPECT_EQ(d.problem, "");
  EXPECT_EQ(d.density(), 1.0);
  EXPECT_EQ(d.withinOne(), 1.0);
  const DepthFigures z = checkDepth(depth_, disparity_, truth_, mask_, kFrame);
  EXPECT_EQ(z.problem, "");
  EXPECT_EQ(z.mismatched, 0);
  EXPECT_EQ(z.not_nan_where_invalid, 0);
  EXPECT_EQ(z.compared, rig_.width * rig_.height);
  EXPECT_LT(z.median_rel_error_vs_truth, 1e-6);
  const CloudFigures c = checkCloud(cloud_, disparity_, truth_, mask_, rig_, kFrame);
  EXPECT_EQ(c.problem, "");
  EXPECT_EQ(c.bad_xy, 0);
  EXPECT_EQ(c.bad_colour, 0);
  EXPECT_EQ(c.validity_mismatch, 0);
  EXPECT_EQ(c.within_one_percent, c.evaluated);
}

TEST_F(SyntheticOutputChecksTest, DisparityWithoutThePrincipalPointOffsetFails) {
  disparity_.min_disparity = 16;
  disparity_.max_disparity = 63;
  setDisparity(truth_.pixel_disparity);
  const DisparityFigures d = checkDisparity(disparity_, truth_, mask_, rig_, kFrame);
  EXPECT_LT(d.withinOne(), 0.01);
  EXPECT_GT(d.mean_abs_error, 12.0);
}

TEST_F(SyntheticOutputChecksTest, MalformedDisparityMessagesAreNamed) {
  disparity_.valid_window.width -= 1;
  EXPECT_NE(checkDisparity(disparity_, truth_, mask_, rig_, kFrame).problem.find("valid_window"),
            std::string::npos);
  setDisparity(truth_.geometric_disparity);
  EXPECT_NE(checkDisparity(disparity_, truth_, mask_, rig_, "right").problem, "");
  disparity_.T = 0.1f;
  EXPECT_NE(checkDisparity(disparity_, truth_, mask_, rig_, kFrame).problem, "");
  disparity_.image.encoding = "16SC1";
  EXPECT_NE(checkDisparity(disparity_, truth_, mask_, rig_, kFrame).problem, "");
}

TEST_F(SyntheticOutputChecksTest, DepthThatIsNotFocalTimesBaselineOverDisparityFails) {
  cv::Mat off = truth_.depth * 1.001;
  fillFloatImage(off, &depth_);
  EXPECT_EQ(checkDepth(depth_, disparity_, truth_, mask_, kFrame).mismatched,
            rig_.width * rig_.height);
  // Invalidate a disparity pixel but keep its depth.
  cv::Mat d = truth_.geometric_disparity.clone();
  d.at<float>(10, 10) = NAN;
  setDisparity(d);
  fillFloatImage(truth_.depth, &depth_);
  EXPECT_EQ(checkDepth(depth_, disparity_, truth_, mask_, kFrame).not_nan_where_invalid, 1);
}

TEST_F(SyntheticOutputChecksTest, PointsOnTheRightCamerasRayFail) {
  makeCloud(rig_.cx_right);
  EXPECT_GT(checkCloud(cloud_, disparity_, truth_, mask_, rig_, kFrame).bad_xy,
            rig_.width * rig_.height / 2);
  cv::Mat d = truth_.geometric_disparity.clone();
  d.at<float>(20, 20) = NAN;
  setDisparity(d);
  makeCloud(rig_.cx_left);
  EXPECT_EQ(checkCloud(cloud_, disparity_, truth_, mask_, rig_, kFrame).validity_mismatch, 1);
  cloud_.height = 1;
  EXPECT_NE(checkCloud(cloud_, disparity_, truth_, mask_, rig_, kFrame).problem, "");
}

}  // namespace
}  // namespace testing_support
}  // namespace embedded_stereo
