// The files source on a side-by-side MJPEG AVI written here with cv::VideoWriter (OpenCV's own
// MJPEG writer and reader, no ffmpeg needed): views against what was written within JPEG
// tolerance, views sharing the frame's buffer, loop, and refusals.
#include <gtest/gtest.h>

#include <opencv2/videoio.hpp>

#include "capture_test_files.h"
#include "embedded_stereo/capture/side_by_side_split.h"
#include "embedded_stereo/capture/side_by_side_video_source.h"
#include "embedded_stereo/capture/stereo_source_factory.h"

namespace embedded_stereo {
namespace {

using capture_test::markedImage;
using capture_test::readMark;
using capture_test::TempDir;

constexpr int kFrames = 3, kWidth = 64, kHeight = 48;

// Writes kFrames side-by-side frames; returns the views written (left, right per frame).
std::vector<std::pair<cv::Mat, cv::Mat>> writeVideo(const std::string& path, int width = kWidth) {
  cv::VideoWriter writer(path, cv::CAP_OPENCV_MJPEG, cv::VideoWriter::fourcc('M', 'J', 'P', 'G'), 10.0,
                         cv::Size(2 * width, kHeight), {cv::VIDEOWRITER_PROP_QUALITY, 95});
  std::vector<std::pair<cv::Mat, cv::Mat>> views;
  if (!writer.isOpened()) return views;
  for (int i = 0; i < kFrames; ++i) {
    cv::Mat frame(kHeight, 2 * width, CV_8UC3);
    views.emplace_back(markedImage(kHeight, width, 40 + 40 * i, i),
                       markedImage(kHeight, width, 60 + 40 * i, 50 + i));
    views.back().first.copyTo(frame(cv::Rect(0, 0, width, kHeight)));
    views.back().second.copyTo(frame(cv::Rect(width, 0, width, kHeight)));
    writer.write(frame);
  }
  return views;
}

double meanAbsDiff(const cv::Mat& a, const cv::Mat& b) {
  cv::Mat diff;
  cv::absdiff(a, b, diff);
  const cv::Scalar m = cv::mean(diff);
  return (m[0] + m[1] + m[2]) / 3.0;
}

StereoSourceOptions videoOptions(const std::string& path) {
  StereoSourceOptions o;
  o.source = "files";
  o.video = path;
  o.rate = 0;
  o.loop = false;
  return o;
}

TEST(SideBySideSplit, ViewsShareTheFrame) {
  cv::Mat frame(10, 20, CV_8UC3, cv::Scalar(1, 2, 3));
  cv::Mat left, right;
  ASSERT_TRUE(splitSideBySide(frame, &left, &right).ok());
  EXPECT_EQ(left.size(), cv::Size(10, 10));
  EXPECT_EQ(right.size(), cv::Size(10, 10));
  EXPECT_EQ(left.data, frame.data);
  EXPECT_EQ(right.data, frame.data + 10 * 3);
  EXPECT_EQ(left.step, frame.step);
  frame.at<cv::Vec3b>(2, 15) = cv::Vec3b(9, 9, 9);
  EXPECT_EQ(right.at<cv::Vec3b>(2, 5), cv::Vec3b(9, 9, 9));
  EXPECT_FALSE(splitSideBySide(cv::Mat(10, 21, CV_8UC1), &left, &right).ok());
  EXPECT_FALSE(splitSideBySide(cv::Mat(), &left, &right).ok());
}

TEST(SideBySideVideoSource, ViewsMatchWhatWasWritten) {
  TempDir dir;
  const std::string path = dir.file("pair.avi");
  const auto written = writeVideo(path);
  ASSERT_EQ(written.size(), size_t(kFrames)) << "OpenCV's MJPEG writer did not open " << path;
  std::unique_ptr<StereoSource> source;
  ASSERT_TRUE(makeStereoSource(videoOptions(path), &source).ok());
  ASSERT_TRUE(source->open().ok());
  for (int i = 0; i < kFrames; ++i) {
    StereoFrame frame;
    const Status status = source->grab(1.0, &frame);
    ASSERT_TRUE(status.ok()) << status.message();
    EXPECT_EQ(frame.encoding, "bgr8");
    ASSERT_EQ(frame.left.size(), cv::Size(kWidth, kHeight));
    ASSERT_EQ(frame.right.size(), cv::Size(kWidth, kHeight));
    // One decoded frame, two views of it: the right view starts half a row in.
    EXPECT_EQ(frame.right.data, frame.left.data + kWidth * 3);
    // JPEG tolerance: these images through imencode at quality 75 differ by 5.3 grey levels
    // on average (95: 2.9); the writer measured about 6. Two different views differ by ~60.
    EXPECT_LT(meanAbsDiff(frame.left, written[i].first), 8.0) << "frame " << i;
    EXPECT_LT(meanAbsDiff(frame.right, written[i].second), 8.0) << "frame " << i;
    // Not the other view:
    EXPECT_GT(meanAbsDiff(frame.left, written[i].second), 40.0);
    EXPECT_NEAR(readMark(frame.left), 40 + 40 * i, 3);
    EXPECT_NEAR(readMark(frame.right), 60 + 40 * i, 3);
  }
  StereoFrame frame;
  const Status end = source->grab(1.0, &frame);
  ASSERT_FALSE(end.ok());
  EXPECT_NE(end.message().find("end of the video"), std::string::npos);
  EXPECT_TRUE(source->finished());
  EXPECT_EQ(source->statistics().delivered, uint64_t(kFrames));
}

TEST(SideBySideVideoSource, LoopsBackToTheFirstFrame) {
  TempDir dir;
  const std::string path = dir.file("pair.avi");
  ASSERT_EQ(writeVideo(path).size(), size_t(kFrames));
  StereoSourceOptions o = videoOptions(path);
  o.loop = true;
  SideBySideVideoSource source(o);
  ASSERT_TRUE(source.open().ok());
  for (int i = 0; i < 2 * kFrames + 1; ++i) {
    StereoFrame frame;
    const Status status = source.grab(1.0, &frame);
    ASSERT_TRUE(status.ok()) << status.message();
    EXPECT_NEAR(readMark(frame.left), 40 + 40 * (i % kFrames), 3) << "delivery " << i;
  }
  EXPECT_FALSE(source.finished());
}

TEST(SideBySideVideoSource, MissingOddAndNonVideoFilesAreRefused) {
  TempDir dir;
  SideBySideVideoSource missing(videoOptions(dir.file("none.avi")));
  Status status = missing.open();
  ASSERT_FALSE(status.ok());
  EXPECT_NE(status.message().find("none.avi"), std::string::npos);
  cv::VideoWriter writer(dir.file("odd2.avi"), cv::CAP_OPENCV_MJPEG,
                         cv::VideoWriter::fourcc('M', 'J', 'P', 'G'), 10.0, cv::Size(65, 48));
  ASSERT_TRUE(writer.isOpened());
  writer.write(cv::Mat(48, 65, CV_8UC3, cv::Scalar(50, 60, 70)));
  writer.release();
  SideBySideVideoSource odd_source(videoOptions(dir.file("odd2.avi")));
  status = odd_source.open();
  // OpenCV's MJPEG writer may round the width; if it kept 65 the split must refuse it.
  cv::VideoCapture probe(dir.file("odd2.avi"));
  cv::Mat f;
  if (probe.read(f) && f.cols % 2 == 1) {
    ASSERT_FALSE(status.ok());
    EXPECT_NE(status.message().find("odd width"), std::string::npos) << status.message();
  }
  std::FILE* text = std::fopen(dir.file("text.avi").c_str(), "w");
  std::fputs("not a video at all", text);
  std::fclose(text);
  SideBySideVideoSource garbage(videoOptions(dir.file("text.avi")));
  EXPECT_FALSE(garbage.open().ok());
}

}  // namespace
}  // namespace embedded_stereo
