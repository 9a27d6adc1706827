// The files source on image-pair sequences written here: globs and printf patterns (content
// and order), loop, rate, and mismatched inputs refused.
#include <gtest/gtest.h>

#include <opencv2/imgcodecs.hpp>

#include "capture_test_files.h"
#include "embedded_stereo/capture/image_pattern.h"
#include "embedded_stereo/capture/image_sequence_source.h"
#include "embedded_stereo/capture/stereo_source_factory.h"

namespace embedded_stereo {
namespace {

using capture_test::markedImage;
using capture_test::readMark;
using capture_test::TempDir;

// Writes `count` pairs left%04d.png / right%04d.png from `first`; left marks 10 + 10 i, right
// marks 15 + 10 i.
void writePairs(const TempDir& dir, int first, int count, cv::Size size = cv::Size(40, 30)) {
  char name[64];
  for (int i = first; i < first + count; ++i) {
    std::snprintf(name, sizeof(name), "left%04d.png", i);
    ASSERT_TRUE(cv::imwrite(dir.file(name), markedImage(size.height, size.width, 10 + 10 * i, i)));
    std::snprintf(name, sizeof(name), "right%04d.png", i);
    ASSERT_TRUE(cv::imwrite(dir.file(name), markedImage(size.height, size.width, 15 + 10 * i, 100 + i)));
  }
}

StereoSourceOptions filesOptions(const std::string& left, const std::string& right) {
  StereoSourceOptions o;
  o.source = "files";
  o.left_pattern = left;
  o.right_pattern = right;
  o.rate = 0;
  o.loop = false;
  return o;
}

TEST(ImageSequenceSource, GlobPlaysPairsInNameOrderWithTheirContent) {
  TempDir dir;
  writePairs(dir, 0, 4);
  std::unique_ptr<StereoSource> source;
  ASSERT_TRUE(makeStereoSource(filesOptions(dir.file("left*.png"), dir.file("right*.png")), &source).ok());
  ASSERT_TRUE(source->open().ok());
  const cv::Mat expected_left = cv::imread(dir.file("left0002.png"), cv::IMREAD_UNCHANGED);
  for (int i = 0; i < 4; ++i) {
    StereoFrame frame;
    const Status status = source->grab(1.0, &frame);
    ASSERT_TRUE(status.ok()) << status.message();
    EXPECT_EQ(frame.encoding, "bgr8");
    EXPECT_EQ(frame.sequence, uint64_t(i));
    EXPECT_EQ(readMark(frame.left), 10 + 10 * i);
    EXPECT_EQ(readMark(frame.right), 15 + 10 * i);
    EXPECT_EQ(frame.left_stamp_ns, frame.right_stamp_ns);
    EXPECT_GT(frame.left_stamp_ns, 1500000000LL * 1000000000LL);  // wall time
    if (i == 2) {
      EXPECT_EQ(cv::norm(frame.left, expected_left, cv::NORM_INF), 0.0);  // PNG: exact
    }
  }
  EXPECT_TRUE(source->finished());
  StereoFrame frame;
  const Status end = source->grab(1.0, &frame);
  ASSERT_FALSE(end.ok());
  EXPECT_NE(end.message().find("end of the sequence"), std::string::npos);
  EXPECT_EQ(source->statistics().delivered, 4u);
  // open() again starts over.
  ASSERT_TRUE(source->open().ok());
  ASSERT_TRUE(source->grab(1.0, &frame).ok());
  EXPECT_EQ(readMark(frame.left), 10);
}

TEST(ImageSequenceSource, PrintfPatternFromStartIndexUntilAFileIsMissing) {
  TempDir dir;
  writePairs(dir, 3, 3);  // 3, 4, 5
  writePairs(dir, 7, 1);  // after a gap: not played
  StereoSourceOptions o = filesOptions(dir.file("left%04d.png"), dir.file("right%04d.png"));
  o.start_index = 3;
  ImageSequenceSource source(o);
  ASSERT_TRUE(source.open().ok());
  EXPECT_EQ(source.pairCount(), 3u);
  for (int i = 3; i < 6; ++i) {
    StereoFrame frame;
    ASSERT_TRUE(source.grab(1.0, &frame).ok());
    EXPECT_EQ(readMark(frame.left), 10 + 10 * i);
    EXPECT_EQ(readMark(frame.right), 15 + 10 * i);
  }
  o.start_index = 0;  // no left0000.png
  ImageSequenceSource missing(o);
  const Status status = missing.open();
  ASSERT_FALSE(status.ok());
  EXPECT_NE(status.message().find("left0000.png"), std::string::npos) << status.message();
}

TEST(ImageSequenceSource, GreyImagesAreMono8) {
  TempDir dir;
  cv::Mat grey = cv::Mat(20, 30, CV_8UC1, cv::Scalar(77));
  ASSERT_TRUE(cv::imwrite(dir.file("l0.png"), grey));
  ASSERT_TRUE(cv::imwrite(dir.file("r0.png"), grey));
  ImageSequenceSource source(filesOptions(dir.file("l*.png"), dir.file("r*.png")));
  ASSERT_TRUE(source.open().ok());
  StereoFrame frame;
  ASSERT_TRUE(source.grab(1.0, &frame).ok());
  EXPECT_EQ(frame.encoding, "mono8");
  EXPECT_EQ(frame.left.type(), CV_8UC1);
  EXPECT_EQ(frame.left.at<uint8_t>(5, 5), 77);
}

TEST(ImageSequenceSource, LoopStartsOverAndCountsOn) {
  TempDir dir;
  writePairs(dir, 0, 2);
  StereoSourceOptions o = filesOptions(dir.file("left*.png"), dir.file("right*.png"));
  o.loop = true;
  ImageSequenceSource source(o);
  ASSERT_TRUE(source.open().ok());
  const int expected[] = {10, 20, 10, 20, 10};
  for (int i = 0; i < 5; ++i) {
    StereoFrame frame;
    ASSERT_TRUE(source.grab(1.0, &frame).ok());
    EXPECT_EQ(readMark(frame.left), expected[i]);
    EXPECT_EQ(frame.sequence, uint64_t(i));
    EXPECT_FALSE(source.finished());
  }
}

// Pacing: deliveries at least a period apart (a lower bound, which a slow machine cannot
// break), and a grab whose pair is due after its timeout fails.
TEST(ImageSequenceSource, RatePacesDeliveries) {
  TempDir dir;
  writePairs(dir, 0, 3);
  StereoSourceOptions o = filesOptions(dir.file("left*.png"), dir.file("right*.png"));
  o.rate = 50.0;
  ImageSequenceSource source(o);
  ASSERT_TRUE(source.open().ok());
  int64_t previous = 0;
  for (int i = 0; i < 3; ++i) {
    StereoFrame frame;
    ASSERT_TRUE(source.grab(1.0, &frame).ok());
    if (i > 0) {
      EXPECT_GE(frame.left_stamp_ns - previous, 19000000);  // 20 ms, less clock jitter
    }
    previous = frame.left_stamp_ns;
  }
  o.rate = 0.2;  // one pair every 5 s
  o.loop = true;
  ImageSequenceSource slow(o);
  ASSERT_TRUE(slow.open().ok());
  StereoFrame frame;
  ASSERT_TRUE(slow.grab(0.05, &frame).ok());  // the first is due at once
  const Status late = slow.grab(0.05, &frame);
  ASSERT_FALSE(late.ok());
  EXPECT_NE(late.message().find("within the timeout"), std::string::npos);
}

TEST(ImageSequenceSource, MismatchedCountsAreRefused) {
  TempDir dir;
  writePairs(dir, 0, 3);
  std::remove(dir.file("right0002.png").c_str());
  ImageSequenceSource source(filesOptions(dir.file("left*.png"), dir.file("right*.png")));
  const Status status = source.open();
  ASSERT_FALSE(status.ok());
  EXPECT_NE(status.message().find("names 3 files"), std::string::npos) << status.message();
  EXPECT_NE(status.message().find("names 2 files"), std::string::npos) << status.message();
}

TEST(ImageSequenceSource, MismatchedSizesAreRefused) {
  TempDir dir;
  writePairs(dir, 0, 3);
  // The first pair of different sizes: open() refuses.
  ASSERT_TRUE(cv::imwrite(dir.file("right0000.png"), markedImage(31, 40, 15, 1)));
  ImageSequenceSource first(filesOptions(dir.file("left*.png"), dir.file("right*.png")));
  Status status = first.open();
  ASSERT_FALSE(status.ok());
  EXPECT_NE(status.message().find("40x31"), std::string::npos) << status.message();
  // A later pair of another size: that grab fails naming the files; the error is counted.
  ASSERT_TRUE(cv::imwrite(dir.file("right0000.png"), markedImage(30, 40, 15, 1)));
  ASSERT_TRUE(cv::imwrite(dir.file("left0001.png"), markedImage(30, 42, 20, 1)));
  ASSERT_TRUE(cv::imwrite(dir.file("right0001.png"), markedImage(30, 42, 25, 1)));
  ImageSequenceSource later(filesOptions(dir.file("left*.png"), dir.file("right*.png")));
  ASSERT_TRUE(later.open().ok());
  StereoFrame frame;
  ASSERT_TRUE(later.grab(1.0, &frame).ok());
  status = later.grab(1.0, &frame);
  ASSERT_FALSE(status.ok());
  EXPECT_NE(status.message().find("left0001.png"), std::string::npos) << status.message();
  EXPECT_NE(status.message().find("differs from the first pair"), std::string::npos);
  EXPECT_EQ(later.statistics().decode_errors, 1u);
  // Grey left, colour right: refused.
  ASSERT_TRUE(cv::imwrite(dir.file("left0000.png"), cv::Mat(30, 40, CV_8UC1, cv::Scalar(1))));
  ImageSequenceSource encodings(filesOptions(dir.file("left*.png"), dir.file("right*.png")));
  status = encodings.open();
  ASSERT_FALSE(status.ok());
  EXPECT_NE(status.message().find("mono8"), std::string::npos) << status.message();
}

TEST(ImageSequenceSource, UnreadableFilesAndEmptyGlobsAreRefused) {
  TempDir dir;
  writePairs(dir, 0, 1);
  std::FILE* f = std::fopen(dir.file("left0000.png").c_str(), "w");
  std::fputs("not an image", f);
  std::fclose(f);
  ImageSequenceSource broken(filesOptions(dir.file("left*.png"), dir.file("right*.png")));
  Status status = broken.open();
  ASSERT_FALSE(status.ok());
  EXPECT_NE(status.message().find("not a readable image"), std::string::npos) << status.message();
  ImageSequenceSource none(filesOptions(dir.file("nothing*.png"), dir.file("right*.png")));
  status = none.open();
  ASSERT_FALSE(status.ok());
  EXPECT_NE(status.message().find("matches no file"), std::string::npos) << status.message();
  std::vector<std::string> paths;
  EXPECT_FALSE(expandImagePattern(dir.file("l%d_%d.png"), 0, &paths).ok());
  EXPECT_FALSE(expandImagePattern(dir.file("l%s.png"), 0, &paths).ok());
}

}  // namespace
}  // namespace embedded_stereo
