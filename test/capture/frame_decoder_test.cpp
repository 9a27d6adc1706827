// FrameDecoder against references: YUYV by the BT.601 formula, Bayer of all four layouts from
// a known colour, MJPEG within JPEG tolerance, grey with a row stride; and the failures.
#include <gtest/gtest.h>

#include <vector>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "embedded_stereo/capture/frame_decoder.h"

namespace embedded_stereo {
namespace {

uint8_t clamp8(double v) { return uint8_t(v < 0 ? 0 : v > 255 ? 255 : v + 0.5); }

TEST(FrameDecoder, YuyvMatchesBt601Reference) {
  const int w = 16, h = 6;
  std::vector<uint8_t> yuyv(size_t(w) * h * 2);
  cv::RNG rng(7);
  for (auto& b : yuyv) b = uint8_t(rng.uniform(16, 236));
  FrameDecoder decoder;
  decoder.configure(PixelFormat::kYuyv, w, h);
  cv::Mat image;
  std::string encoding;
  ASSERT_TRUE(decoder.decode(yuyv.data(), yuyv.size(), 0, &image, &encoding).ok());
  EXPECT_EQ(encoding, "bgr8");
  ASSERT_EQ(image.type(), CV_8UC3);
  ASSERT_EQ(image.size(), cv::Size(w, h));
  int worst = 0;
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      const uint8_t* macro = &yuyv[(size_t(y) * w + (x & ~1)) * 2];
      const double Y = macro[x & 1 ? 2 : 0], U = macro[1] - 128.0, V = macro[3] - 128.0;
      // ITU-R BT.601, studio swing (what OpenCV's YUV2BGR_YUYV implements).
      const double c = 1.164 * (Y - 16);
      const cv::Vec3b ref(clamp8(c + 2.018 * U), clamp8(c - 0.391 * U - 0.813 * V), clamp8(c + 1.596 * V));
      const cv::Vec3b got = image.at<cv::Vec3b>(y, x);
      for (int k = 0; k < 3; ++k) worst = std::max(worst, std::abs(int(got[k]) - int(ref[k])));
    }
  }
  EXPECT_LE(worst, 3);
}

// A uniform colour sampled through each sensor layout must come back as that colour.
TEST(FrameDecoder, BayerLayoutsGiveTheSampledColour) {
  const cv::Vec3b bgr(30, 120, 220);
  const struct {
    const char* name;
    const char* layout;  // colours of the 2x2 cell, row-major
  } cases[] = {{"rggb", "RGGB"}, {"bggr", "BGGR"}, {"gbrg", "GBRG"}, {"grbg", "GRBG"}};
  for (const auto& c : cases) {
    const int w = 12, h = 8;
    cv::Mat mosaic(h, w, CV_8UC1);
    for (int y = 0; y < h; ++y) {
      for (int x = 0; x < w; ++x) {
        const char colour = c.layout[(y % 2) * 2 + (x % 2)];
        mosaic.at<uint8_t>(y, x) = colour == 'B' ? bgr[0] : colour == 'G' ? bgr[1] : bgr[2];
      }
    }
    int code = 0;
    ASSERT_TRUE(parseBayerPattern(c.name, &code).ok());
    FrameDecoder decoder;
    decoder.configure(PixelFormat::kBayer, w, h, code);
    cv::Mat image;
    std::string encoding;
    ASSERT_TRUE(decoder.decode(mosaic.data, mosaic.total(), 0, &image, &encoding).ok());
    EXPECT_EQ(encoding, "bgr8");
    const cv::Vec3b got = image.at<cv::Vec3b>(h / 2, w / 2);
    for (int k = 0; k < 3; ++k) EXPECT_NEAR(got[k], bgr[k], 2) << c.name << " channel " << k;
  }
  int code;
  EXPECT_FALSE(parseBayerPattern("rgbg", &code).ok());
}

TEST(FrameDecoder, MjpegWithinJpegToleranceIntoAReusedBuffer) {
  cv::Mat reference(48, 64, CV_8UC3);
  for (int y = 0; y < reference.rows; ++y) {
    for (int x = 0; x < reference.cols; ++x) reference.at<cv::Vec3b>(y, x) = cv::Vec3b(x * 4, y * 5, 128);
  }
  std::vector<uchar> jpeg;
  ASSERT_TRUE(cv::imencode(".jpg", reference, jpeg, {cv::IMWRITE_JPEG_QUALITY, 95}));
  FrameDecoder decoder;
  decoder.configure(PixelFormat::kMjpeg, 64, 48);
  cv::Mat first, second;
  std::string encoding;
  ASSERT_TRUE(decoder.decode(jpeg.data(), jpeg.size(), 0, &first, &encoding).ok());
  EXPECT_EQ(encoding, "bgr8");
  cv::Mat diff;
  cv::absdiff(first, reference, diff);
  EXPECT_LE(cv::mean(diff)[0] + cv::mean(diff)[1] + cv::mean(diff)[2], 6.0);
  const uchar* buffer = first.data;
  ASSERT_TRUE(decoder.decode(jpeg.data(), jpeg.size(), 0, &second, &encoding).ok());
  EXPECT_EQ(second.data, buffer);  // no allocation for the next frame

  // A JPEG of another size, a truncated one and garbage are refused.
  FrameDecoder other;
  other.configure(PixelFormat::kMjpeg, 32, 48);
  EXPECT_FALSE(other.decode(jpeg.data(), jpeg.size(), 0, &first, &encoding).ok());
  std::vector<uchar> garbage(500, 0x55);
  EXPECT_FALSE(decoder.decode(garbage.data(), garbage.size(), 0, &first, &encoding).ok());
  EXPECT_FALSE(decoder.decode(jpeg.data(), 20, 0, &first, &encoding).ok());
}

TEST(FrameDecoder, GreyHonoursTheRowStrideAndRefusesShortBuffers) {
  const int w = 10, h = 4, stride = 16;
  std::vector<uint8_t> raw(size_t(stride) * h, 0);
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) raw[size_t(y) * stride + x] = uint8_t(y * 10 + x);
  }
  FrameDecoder decoder;
  decoder.configure(PixelFormat::kGrey, w, h);
  cv::Mat image;
  std::string encoding;
  ASSERT_TRUE(decoder.decode(raw.data(), raw.size(), stride, &image, &encoding).ok());
  EXPECT_EQ(encoding, "mono8");
  EXPECT_EQ(image.at<uint8_t>(3, 9), 39);
  EXPECT_EQ(image.at<uint8_t>(2, 0), 20);
  raw[0] = 99;  // the image does not refer to the driver's buffer
  EXPECT_EQ(image.at<uint8_t>(0, 0), 0);
  const Status short_buffer = decoder.decode(raw.data(), raw.size() - 7, stride, &image, &encoding);
  ASSERT_FALSE(short_buffer.ok());
  EXPECT_NE(short_buffer.message().find("too short"), std::string::npos);
  FrameDecoder yuyv;
  yuyv.configure(PixelFormat::kYuyv, w, h);
  EXPECT_FALSE(yuyv.decode(raw.data(), size_t(w) * h, 0, &image, &encoding).ok());
}

TEST(FrameDecoder, PixelFormatNames) {
  PixelFormat f;
  EXPECT_TRUE(parsePixelFormat("grey", &f).ok());
  EXPECT_EQ(f, PixelFormat::kGrey);
  EXPECT_TRUE(parsePixelFormat("mjpeg", &f).ok());
  EXPECT_EQ(f, PixelFormat::kMjpeg);
  const Status s = parsePixelFormat("h264", &f);
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.message().find("h264"), std::string::npos);
}

}  // namespace
}  // namespace embedded_stereo
