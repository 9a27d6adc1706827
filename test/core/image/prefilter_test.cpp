// Prefilters against plain per-pixel definitions (replicated borders), and grey conversion.
#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>

#include "embedded_stereo/core/grey_image.h"
#include "embedded_stereo/core/prefilter.h"
#include "../../support/test_data.h"

namespace embedded_stereo {
namespace {

int at(const cv::Mat& m, int y, int x) {
  y = std::clamp(y, 0, m.rows - 1);
  x = std::clamp(x, 0, m.cols - 1);
  return m.depth() == CV_8U ? m.at<uint8_t>(y, x) : m.at<uint16_t>(y, x);
}

// The definitions of prefilter.h, pixel by pixel.
int expected(const cv::Mat& g, Prefilter p, int cap, int y, int x) {
  const bool wide = g.depth() == CV_16U;
  switch (p) {
    case Prefilter::kGaussian: {
      static const int k[5] = {1, 4, 6, 4, 1};
      int s = 0;
      for (int j = 0; j < 5; ++j)
        for (int i = 0; i < 5; ++i) s += k[j] * k[i] * at(g, y + j - 2, x + i - 2);
      return (s + 128) >> 8;
    }
    case Prefilter::kLoG: {
      static const int k[5][5] = {{0, 0, -1, 0, 0}, {0, -1, -2, -1, 0}, {-1, -2, 16, -2, -1},
                                  {0, -1, -2, -1, 0}, {0, 0, -1, 0, 0}};
      int s = 0;
      for (int j = 0; j < 5; ++j)
        for (int i = 0; i < 5; ++i) s += k[j][i] * at(g, y + j - 2, x + i - 2);
      const int v = (wide ? 32768 : 128) + (s >> 3);
      return std::clamp(v, 0, wide ? 65535 : 255);
    }
    case Prefilter::kSobelX: {
      const int c = wide ? cap * 256 : cap;
      int s = 0;
      for (int j = -1; j <= 1; ++j) s += (j == 0 ? 2 : 1) * (at(g, y + j, x + 1) - at(g, y + j, x - 1));
      return std::clamp(s, -c, c) + c;
    }
    case Prefilter::kNone: return at(g, y, x);
  }
  return -1;
}

TEST(Prefilter, EveryFilterMatchesItsDefinition) {
  for (int type : {CV_8UC1, CV_16UC1}) {
    for (cv::Size size : {cv::Size(1, 1), cv::Size(3, 2), cv::Size(37, 23), cv::Size(64, 5)}) {
      const cv::Mat g = testing_support::randomImage(size.height, size.width, type, 5, 3);
      for (Prefilter p : {Prefilter::kNone, Prefilter::kGaussian, Prefilter::kLoG, Prefilter::kSobelX}) {
        for (int cap : {1, 31, 63}) {
          cv::Mat out;
          applyPrefilter(g, p, cap, &out);
          ASSERT_EQ(out.size(), g.size());
          ASSERT_EQ(out.type(), g.type());
          for (int y = 0; y < g.rows; ++y)
            for (int x = 0; x < g.cols; ++x)
              ASSERT_EQ(at(out, y, x), expected(g, p, cap, y, x))
                  << toString(p) << " cap " << cap << " at " << x << "," << y << " size " << size;
        }
      }
    }
  }
}

TEST(Prefilter, ReusesTheOutputBufferAndNeverFiltersInPlace) {
  const cv::Mat g = testing_support::randomImage(20, 30, CV_8UC1, 1);
  cv::Mat out;
  applyPrefilter(g, Prefilter::kSobelX, 31, &out);
  const uint8_t* data = out.data;
  applyPrefilter(g, Prefilter::kSobelX, 31, &out);
  EXPECT_EQ(out.data, data);
  cv::Mat alias = g.clone(), copy = g.clone();
  cv::Mat reference;
  applyPrefilter(copy, Prefilter::kGaussian, 31, &reference);
  applyPrefilter(alias, Prefilter::kGaussian, 31, &alias);
  EXPECT_EQ(cv::norm(alias, reference, cv::NORM_INF), 0);
  applyPrefilter(g, Prefilter::kNone, 31, &out);
  EXPECT_EQ(out.data, g.data);  // kNone is a header, no copy
}

TEST(GreyImage, ConvertsEveryEncodingAndRejectsOthers) {
  cv::Mat bgr(4, 5, CV_8UC3, cv::Scalar(10, 20, 30)), grey;
  PixelEncoding e;
  ASSERT_TRUE(parseEncoding("bgr8", &e).ok());
  ASSERT_TRUE(toGrey(bgr, e, &grey).ok());
  EXPECT_EQ(grey.type(), CV_8UC1);
  cv::Mat rgb;
  cv::cvtColor(bgr, rgb, cv::COLOR_BGR2RGB);
  cv::Mat grey_rgb;
  ASSERT_TRUE(parseEncoding("rgb8", &e).ok());
  ASSERT_TRUE(toGrey(rgb, e, &grey_rgb).ok());
  EXPECT_EQ(cv::norm(grey, grey_rgb, cv::NORM_INF), 0);
  for (const char* name : {"mono8", "mono16", "rgba8", "bgra8"}) EXPECT_TRUE(parseEncoding(name, &e).ok());
  const Status bad = parseEncoding("32FC1", &e);
  EXPECT_FALSE(bad.ok());
  EXPECT_NE(bad.message().find("32FC1"), std::string::npos);
  EXPECT_NE(bad.message().find("mono8"), std::string::npos);
  ASSERT_TRUE(parseEncoding("mono16", &e).ok());
  EXPECT_FALSE(toGrey(bgr, e, &grey).ok());  // data does not match the encoding
  EXPECT_FALSE(toGrey(cv::Mat(), e, &grey).ok());
}

}  // namespace
}  // namespace embedded_stereo
