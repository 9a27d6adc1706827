// AffineRectifier: bit-exact against a per-pixel reference of the documented fixed-point
// arithmetic (every type, odd sizes, strided input), exact identity and integer shifts, zero
// outside the image, agreement with cv::warpAffine on a real image, and the refusals.
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include "embedded_stereo/core/rectification/affine_rectifier.h"
#include "../../support/test_data.h"

namespace embedded_stereo {
namespace {

using testing_support::randomImage;

// The documented arithmetic, pixel by pixel, written out without the rectifier's maps: the
// source from the double inverse matrix, rounded to 1/256, split into integer and fraction,
// horizontal then vertical weighting, one rounding at the end.
template <typename T>
cv::Mat referenceRectify(const cv::Mat& raw, const AffineCorrection& correction) {
  const cv::Matx23d m = affineInverseMatrix(correction, raw.size());
  const int w = raw.cols, h = raw.rows, channels = raw.channels();
  cv::Mat out(raw.size(), raw.type(), cv::Scalar::all(0));
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      const double sx = m(0, 0) * x + m(0, 1) * y + m(0, 2);
      const double sy = m(1, 0) * x + m(1, 1) * y + m(1, 2);
      const long long fxp = std::llround(sx * 256.0), fyp = std::llround(sy * 256.0);
      if (fxp < 0 || fyp < 0 || fxp > 256LL * (w - 1) || fyp > 256LL * (h - 1)) continue;
      const int x0 = static_cast<int>(fxp / 256), y0 = static_cast<int>(fyp / 256);
      const uint64_t fx = static_cast<uint64_t>(fxp % 256), fy = static_cast<uint64_t>(fyp % 256);
      const int x1 = std::min(x0 + 1, w - 1), y1 = std::min(y0 + 1, h - 1);
      for (int c = 0; c < channels; ++c) {
        const auto at = [&](int yy, int xx) -> uint64_t { return raw.ptr<T>(yy)[xx * channels + c]; };
        const uint64_t top = at(y0, x0) * (256 - fx) + at(y0, x1) * fx;
        const uint64_t bottom = at(y1, x0) * (256 - fx) + at(y1, x1) * fx;
        out.ptr<T>(y)[x * channels + c] = static_cast<T>((top * (256 - fy) + bottom * fy + 32768) >> 16);
      }
    }
  }
  return out;
}

cv::Mat reference(const cv::Mat& raw, const AffineCorrection& correction) {
  return raw.depth() == CV_16U ? referenceRectify<uint16_t>(raw, correction)
                               : referenceRectify<uint8_t>(raw, correction);
}

int countDifferent(const cv::Mat& a, const cv::Mat& b) {
  cv::Mat diff;
  cv::absdiff(a, b, diff);
  return cv::countNonZero(diff.reshape(1));
}

std::vector<AffineCorrection> someCorrections() {
  std::vector<AffineCorrection> list;
  AffineCorrection c;
  c.roll_degrees = 1.5; c.tx = -2.7; c.ty = 3.2;
  list.push_back(c);
  c = AffineCorrection{};
  c.roll_degrees = -12.0; c.scale = 1.2; c.tx = 0.5;
  list.push_back(c);
  c = AffineCorrection{};
  c.roll_degrees = 0.3; c.scale = 0.85; c.ty = -1.75; c.centre_x = 3.0; c.centre_y = 40.0;
  list.push_back(c);
  c = AffineCorrection{};
  c.tx = 0.5; c.ty = 0.5;  // exact halves: the ties of the rounding
  list.push_back(c);
  return list;
}

TEST(AffineRectifierTest, BitExactAgainstReferenceForEveryTypeSizeAndStride) {
  const int types[] = {CV_8UC1, CV_8UC3, CV_8UC4, CV_16UC1};
  const cv::Size sizes[] = {cv::Size(97, 61), cv::Size(33, 17), cv::Size(1, 9), cv::Size(64, 48)};
  unsigned seed = 1;
  for (const int type : types) {
    for (const cv::Size& size : sizes) {
      for (const AffineCorrection& c : someCorrections()) {
        for (const int pad : {0, 7}) {
          SCOPED_TRACE(cv::typeToString(type) + " " + std::to_string(size.width) + "x" +
                       std::to_string(size.height) + " pad " + std::to_string(pad) + " roll " +
                       std::to_string(c.roll_degrees));
          const cv::Mat raw = randomImage(size.height, size.width, type, seed++, pad);
          ASSERT_EQ(raw.isContinuous(), pad == 0 || size.height == 1);
          AffineCorrection fitted = c;
          if (std::abs(fitted.tx) > size.width / 4.0) fitted.tx = 0;
          if (std::abs(fitted.ty) > size.height / 4.0) fitted.ty = 0;
          if (fitted.centre_x > size.width - 1) fitted.centre_x = -1;
          if (fitted.centre_y > size.height - 1) fitted.centre_y = -1;
          AffineRectifier rectifier;
          const Status configured = rectifier.configure(fitted, size);
          ASSERT_TRUE(configured.ok()) << configured.message();
          cv::Mat out;
          const Status applied = rectifier.apply(raw, &out);
          ASSERT_TRUE(applied.ok()) << applied.message();
          ASSERT_EQ(out.type(), type);
          ASSERT_EQ(out.size(), size);
          EXPECT_EQ(countDifferent(out, reference(raw, fitted)), 0);
        }
      }
    }
  }
}

TEST(AffineRectifierTest, IdentityGivesTheInputBackExactly) {
  for (const int type : {CV_8UC1, CV_8UC3, CV_16UC1}) {
    const cv::Mat raw = randomImage(51, 77, type, 5, 3);
    AffineRectifier rectifier;
    ASSERT_TRUE(rectifier.configure(AffineCorrection{}, raw.size()).ok());
    cv::Mat out;
    ASSERT_TRUE(rectifier.apply(raw, &out).ok());
    // Everywhere, borders included: on the last column / row the weight beyond is 0.
    EXPECT_EQ(countDifferent(out, raw), 0) << cv::typeToString(type);
  }
}

TEST(AffineRectifierTest, IntegerShiftMovesPixelsExactlyAndZeroesWhatComesFromOutside) {
  const cv::Mat raw = randomImage(40, 60, CV_8UC1, 9, 5);
  AffineCorrection c;
  c.tx = 3.0;
  c.ty = -2.0;
  AffineRectifier rectifier;
  ASSERT_TRUE(rectifier.configure(c, raw.size()).ok());
  cv::Mat out;
  ASSERT_TRUE(rectifier.apply(raw, &out).ok());
  int checked = 0;
  for (int y = 0; y < out.rows; ++y) {
    for (int x = 0; x < out.cols; ++x) {
      const int sx = x - 3, sy = y + 2;  // rectified = raw + (tx, ty)
      const bool inside = sx >= 0 && sy < raw.rows;
      ASSERT_EQ(out.at<uint8_t>(y, x), inside ? raw.at<uint8_t>(sy, sx) : 0) << x << "," << y;
      checked += inside;
    }
  }
  EXPECT_EQ(checked, (60 - 3) * (40 - 2));
}

TEST(AffineRectifierTest, OutputIsReusedWithoutReallocation) {
  const cv::Mat raw = randomImage(30, 45, CV_8UC1, 2);
  AffineCorrection c;
  c.roll_degrees = 2.0;
  AffineRectifier rectifier;
  ASSERT_TRUE(rectifier.configure(c, raw.size()).ok());
  cv::Mat out;
  ASSERT_TRUE(rectifier.apply(raw, &out).ok());
  const uint8_t* data = out.data;
  const cv::Mat other = randomImage(30, 45, CV_8UC1, 3, 4);
  ASSERT_TRUE(rectifier.apply(other, &out).ok());
  EXPECT_EQ(out.data, data);
  EXPECT_EQ(countDifferent(out, reference(other, c)), 0);
}

TEST(AffineRectifierTest, AgreesWithWarpAffineOnARealImage) {
  testing_support::GroundTruthScene aloe;
  if (!testing_support::loadAloeScene(&aloe)) GTEST_SKIP() << "opencv-doc's Aloe pair is absent";
  cv::Mat grey;
  cv::cvtColor(aloe.right, grey, cv::COLOR_BGR2GRAY);
  AffineCorrection c;
  c.roll_degrees = 1.5;
  c.tx = -2.7;
  c.ty = 3.2;
  c.scale = 1.01;
  AffineRectifier rectifier;
  ASSERT_TRUE(rectifier.configure(c, grey.size()).ok());
  cv::Mat ours, opencv;
  ASSERT_TRUE(rectifier.apply(grey, &ours).ok());
  cv::warpAffine(grey, opencv, cv::Mat(affineInverseMatrix(c, grey.size())), grey.size(),
                 cv::INTER_LINEAR | cv::WARP_INVERSE_MAP, cv::BORDER_CONSTANT, cv::Scalar(0));
  // Compare where both are inside by a margin (the borders differ by definition).
  cv::Mat inside = ours > 0;
  cv::erode(inside, inside, cv::Mat::ones(5, 5, CV_8U));
  cv::Mat diff;
  cv::absdiff(ours, opencv, diff);
  double max_diff = 0;
  cv::minMaxLoc(diff, nullptr, &max_diff, nullptr, nullptr, inside);
  const int compared = cv::countNonZero(inside);
  const int beyond_one = cv::countNonZero((diff > 1) & inside);
  // Exact bilinear interpolation in doubles at the exact source position, as the fair judge:
  // OpenCV quantizes the source position to 1/32 pixel, we to 1/256.
  const cv::Matx23d m = affineInverseMatrix(c, grey.size());
  double max_exact_diff = 0;
  for (int y = 0; y < grey.rows; ++y) {
    for (int x = 0; x < grey.cols; ++x) {
      if (!inside.at<uint8_t>(y, x)) continue;
      const double sx = m(0, 0) * x + m(0, 1) * y + m(0, 2), sy = m(1, 0) * x + m(1, 1) * y + m(1, 2);
      const int x0 = static_cast<int>(std::floor(sx)), y0 = static_cast<int>(std::floor(sy));
      const double fx = sx - x0, fy = sy - y0;
      const auto p = [&](int yy, int xx) { return double(grey.at<uint8_t>(yy, xx)); };
      const double exact = (1 - fy) * ((1 - fx) * p(y0, x0) + fx * p(y0, x0 + 1)) +
                           fy * ((1 - fx) * p(y0 + 1, x0) + fx * p(y0 + 1, x0 + 1));
      max_exact_diff = std::max(max_exact_diff, std::abs(ours.at<uint8_t>(y, x) - exact));
    }
  }
  std::printf("AffineRectifier vs cv::warpAffine on Aloe: %d pixels, max |diff| %.0f, %d beyond 1; "
              "vs exact bilinear: max |diff| %.3f\n", compared, max_diff, beyond_one, max_exact_diff);
  EXPECT_GT(compared, static_cast<int>(grey.total() * 9 / 10));
  // Within 1 grey level of warpAffine but on a few strong edges, where OpenCV's coarser
  // position (1/32 px) costs it one more level; never beyond 2.
  EXPECT_LE(beyond_one, compared / 10000);
  EXPECT_LE(max_diff, 2.0);
  // Within 1 grey level of the exact interpolation everywhere.
  EXPECT_LE(max_exact_diff, 1.0);
}

TEST(AffineRectifierTest, RefusesBadConfigurationAndInput) {
  AffineRectifier rectifier;
  cv::Mat out;
  const cv::Mat raw = randomImage(20, 30, CV_8UC1, 1);
  const Status unconfigured = rectifier.apply(raw, &out);
  EXPECT_FALSE(unconfigured.ok());
  EXPECT_NE(unconfigured.message().find("not configured"), std::string::npos);
  EXPECT_FALSE(rectifier.configure(AffineCorrection{}, cv::Size()).ok());
  EXPECT_FALSE(rectifier.configure(AffineCorrection{}, cv::Size(-3, 4)).ok());
  AffineCorrection bad;
  bad.roll_degrees = 40.0;
  EXPECT_FALSE(rectifier.configure(bad, raw.size()).ok());
  EXPECT_FALSE(rectifier.configured());

  ASSERT_TRUE(rectifier.configure(AffineCorrection{}, raw.size()).ok());
  EXPECT_TRUE(rectifier.configured());
  const Status wrong_size = rectifier.apply(randomImage(21, 30, CV_8UC1, 1), &out);
  EXPECT_FALSE(wrong_size.ok());
  EXPECT_NE(wrong_size.message().find("21"), std::string::npos) << wrong_size.message();
  const Status wrong_type = rectifier.apply(cv::Mat(20, 30, CV_32FC1, cv::Scalar(0)), &out);
  EXPECT_FALSE(wrong_type.ok());
  EXPECT_NE(wrong_type.message().find("unsupported"), std::string::npos) << wrong_type.message();
  EXPECT_FALSE(rectifier.apply(cv::Mat(20, 30, CV_8UC2, cv::Scalar(0)), &out).ok());
  EXPECT_FALSE(rectifier.apply(cv::Mat(), &out).ok());
  EXPECT_FALSE(rectifier.apply(raw, nullptr).ok());
  cv::Mat same = raw.clone();
  const Status in_place = rectifier.apply(same, &same);
  EXPECT_FALSE(in_place.ok());
  EXPECT_NE(in_place.message().find("shares memory"), std::string::npos);
  // A failed configure keeps the previous configuration.
  EXPECT_FALSE(rectifier.configure(bad, raw.size()).ok());
  EXPECT_TRUE(rectifier.apply(raw, &out).ok());
}

}  // namespace
}  // namespace embedded_stereo
