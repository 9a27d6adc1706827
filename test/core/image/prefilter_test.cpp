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
          cv::Mat buffer;
          const cv::Mat out = applyPrefilter(g, p, cap, &buffer);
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

TEST(Prefilter, ReusesTheBufferAndNeverFiltersInPlace) {
  const cv::Mat g = testing_support::randomImage(20, 30, CV_8UC1, 1);
  cv::Mat buffer;
  const cv::Mat first = applyPrefilter(g, Prefilter::kSobelX, 31, &buffer);
  EXPECT_EQ(first.data, buffer.data);
  const uint8_t* data = buffer.data;
  applyPrefilter(g, Prefilter::kSobelX, 31, &buffer);
  EXPECT_EQ(buffer.data, data);
  cv::Mat alias = g.clone(), copy = g.clone(), reference_buffer;
  const cv::Mat reference = applyPrefilter(copy, Prefilter::kGaussian, 31, &reference_buffer);
  const cv::Mat filtered = applyPrefilter(alias, Prefilter::kGaussian, 31, &alias);
  EXPECT_EQ(cv::norm(filtered, reference, cv::NORM_INF), 0);
  const cv::Mat none = applyPrefilter(g, Prefilter::kNone, 31, &buffer);
  EXPECT_EQ(none.data, g.data);  // kNone is a header, no copy
  EXPECT_EQ(buffer.data, data);  // and leaves the buffer alone
}

// The run-time prefilter switch of issue 7: a frame without prefilter, then a filtered frame
// of the same size through the same buffer must not write into the first frame's image
// (with a message's buffer, freed by then, that was a heap-use-after-free).
TEST(Prefilter, TheBufferNeverBecomesAViewOfAnInput) {
  for (int type : {CV_8UC1, CV_16UC1}) {
    cv::Mat first = testing_support::randomImage(24, 40, type, 7);
    const cv::Mat first_copy = first.clone();
    // A header on memory the caller owns, as a ROS message's buffer is.
    const cv::Mat first_view(first.rows, first.cols, first.type(), first.data, first.step);
    const cv::Mat second = testing_support::randomImage(24, 40, type, 8);
    cv::Mat buffer, expected_buffer;
    applyPrefilter(first_view, Prefilter::kNone, 31, &buffer);
    for (Prefilter p : {Prefilter::kSobelX, Prefilter::kGaussian, Prefilter::kLoG}) {
      const cv::Mat filtered = applyPrefilter(second, p, 31, &buffer);
      EXPECT_NE(filtered.data, first.data) << toString(p);
      EXPECT_EQ(cv::norm(first, first_copy, cv::NORM_INF), 0) << toString(p) << " wrote into the input";
      const cv::Mat expected = applyPrefilter(second.clone(), p, 31, &expected_buffer);
      EXPECT_EQ(cv::norm(filtered, expected, cv::NORM_INF), 0) << toString(p);
      applyPrefilter(first_view, Prefilter::kNone, 31, &buffer);
    }
  }
}

TEST(GreyImage, ConvertsEveryEncodingAndRejectsOthers) {
  cv::Mat bgr(4, 5, CV_8UC3, cv::Scalar(10, 20, 30)), buffer, grey;
  PixelEncoding e;
  ASSERT_TRUE(parseEncoding("bgr8", &e).ok());
  ASSERT_TRUE(toGrey(bgr, e, &buffer, &grey).ok());
  EXPECT_EQ(grey.type(), CV_8UC1);
  EXPECT_EQ(grey.data, buffer.data);
  cv::Mat rgb;
  cv::cvtColor(bgr, rgb, cv::COLOR_BGR2RGB);
  cv::Mat rgb_buffer, grey_rgb;
  ASSERT_TRUE(parseEncoding("rgb8", &e).ok());
  ASSERT_TRUE(toGrey(rgb, e, &rgb_buffer, &grey_rgb).ok());
  EXPECT_EQ(cv::norm(grey, grey_rgb, cv::NORM_INF), 0);
  for (const char* name : {"mono8", "mono16", "rgba8", "bgra8"}) EXPECT_TRUE(parseEncoding(name, &e).ok());
  const Status bad = parseEncoding("32FC1", &e);
  EXPECT_FALSE(bad.ok());
  EXPECT_NE(bad.message().find("32FC1"), std::string::npos);
  EXPECT_NE(bad.message().find("mono8"), std::string::npos);
  ASSERT_TRUE(parseEncoding("mono16", &e).ok());
  EXPECT_FALSE(toGrey(bgr, e, &buffer, &grey).ok());  // data does not match the encoding
  EXPECT_FALSE(toGrey(cv::Mat(), e, &buffer, &grey).ok());
}

// A mono frame (returned as a header, no copy), then a colour frame of the same size through
// the same buffer: the conversion must not write into the mono frame's memory.
TEST(GreyImage, TheBufferNeverBecomesAViewOfAnInput) {
  cv::Mat mono = testing_support::randomImage(6, 9, CV_8UC1, 3);
  const cv::Mat mono_copy = mono.clone();
  const cv::Mat mono_view(mono.rows, mono.cols, CV_8UC1, mono.data, mono.step);
  cv::Mat bgr(6, 9, CV_8UC3, cv::Scalar(200, 100, 50)), buffer, grey;
  ASSERT_TRUE(toGrey(mono_view, PixelEncoding::kMono8, &buffer, &grey).ok());
  EXPECT_EQ(grey.data, mono.data);  // mono: no copy
  EXPECT_TRUE(buffer.empty());
  ASSERT_TRUE(toGrey(bgr, PixelEncoding::kBgr8, &buffer, &grey).ok());
  EXPECT_NE(grey.data, mono.data);
  EXPECT_EQ(cv::norm(mono, mono_copy, cv::NORM_INF), 0) << "the conversion wrote into the mono input";
  cv::Mat expected;
  cv::cvtColor(bgr, expected, cv::COLOR_BGR2GRAY);
  EXPECT_EQ(cv::norm(grey, expected, cv::NORM_INF), 0);
}

}  // namespace
}  // namespace embedded_stereo
