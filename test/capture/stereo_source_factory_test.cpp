// makeStereoSource(): every kind made from its options, invalid options refused by name,
// fpga handed to makeFpgaStereoSource().
#include <gtest/gtest.h>

#include "embedded_stereo/capture/stereo_source_factory.h"

namespace embedded_stereo {
namespace {

Status make(const StereoSourceOptions& o, std::unique_ptr<StereoSource>* source) {
  return makeStereoSource(o, source);
}

void expectRefused(const StereoSourceOptions& o, const std::string& words) {
  std::unique_ptr<StereoSource> source;
  const Status status = make(o, &source);
  ASSERT_FALSE(status.ok()) << "accepted: expected a refusal naming " << words;
  EXPECT_NE(status.message().find(words), std::string::npos) << status.message();
  EXPECT_EQ(source, nullptr);
}

TEST(StereoSourceFactory, MakesEachKind) {
  std::unique_ptr<StereoSource> source;
  StereoSourceOptions o;
  o.source = "v4l2";
  o.left_device = "/dev/video4";
  o.right_device = "/dev/video6";
  ASSERT_TRUE(make(o, &source).ok());
  EXPECT_EQ(source->describe(), "v4l2 /dev/video4 + /dev/video6");
  EXPECT_FALSE(source->recorded()) << "a live camera never waits for the pipeline";
  o.source = "side_by_side";
  o.device = "/dev/video2";
  ASSERT_TRUE(make(o, &source).ok());
  EXPECT_EQ(source->describe(), "side_by_side /dev/video2");
  EXPECT_FALSE(source->recorded());
  o.source = "files";
  o.left_pattern = "/data/l*.png";
  o.right_pattern = "/data/r*.png";
  ASSERT_TRUE(make(o, &source).ok());
  EXPECT_EQ(source->describe(), "files /data/l*.png + /data/r*.png");
  EXPECT_TRUE(source->recorded()) << "a recording's first pair waits for the pipeline";
  o.left_pattern = o.right_pattern = "";
  o.video = "/data/sbs.avi";
  ASSERT_TRUE(make(o, &source).ok());
  EXPECT_NE(source->describe().find("/data/sbs.avi"), std::string::npos);
  EXPECT_TRUE(source->recorded());
}

TEST(StereoSourceFactory, RefusesInvalidOptionsByName) {
  StereoSourceOptions o;
  o.source = "usb";
  expectRefused(o, "source 'usb' unknown");
  o.source = "v4l2";
  o.right_device = o.left_device;
  expectRefused(o, "both /dev/video0");
  o.right_device = "/dev/video1";
  o.max_skew = 0;
  expectRefused(o, "max_skew");
  o.max_skew = 0.01;
  o.pixel_format = "nv12";
  expectRefused(o, "pixel_format 'nv12'");
  o.pixel_format = "bayer";
  o.bayer_pattern = "rgb";
  expectRefused(o, "bayer_pattern 'rgb'");
  o.pixel_format = "grey";
  o.width = 0;
  expectRefused(o, "width 0");
  o.width = 640;
  o.rate = -1;
  expectRefused(o, "rate");
  o.rate = 30;
  o.buffers = 1;
  expectRefused(o, "buffers 1");
  o.buffers = 4;
  o.source = "side_by_side";
  o.width = 641;
  expectRefused(o, "odd");
  o.source = "files";
  expectRefused(o, "left_pattern and right_pattern");
  o.video = "/x.avi";
  o.left_pattern = "/l*.png";
  expectRefused(o, "not both");
  o.source = "fpga";
  o.fpga_device = "";
  expectRefused(o, "fpga_device");
  o.fpga_device = "model";
  o.width = 800;  // the camera interfaces take at most 640x480
  expectRefused(o, "16..640 x 16..480");
  o.width = 640;
  o.max_skew = 0;
  expectRefused(o, "max_skew");
}

TEST(StereoSourceFactory, FpgaGoesToTheFpgaSource) {
  StereoSourceOptions o;
  o.source = "fpga";
  o.fpga_device = "model";
  o.pixel_format = "yuyv";  // the default; not used by the grey FPGA cameras, so not refused
  std::unique_ptr<StereoSource> source;
  const Status status = make(o, &source);
  ASSERT_TRUE(status.ok()) << status.message();
  ASSERT_NE(source, nullptr);
  EXPECT_EQ(source->describe(), "fpga model");
  EXPECT_FALSE(source->recorded());
}

}  // namespace
}  // namespace embedded_stereo
