// V4L2 failure paths on what exists without a camera: no such device, things that are not
// video capture devices (/dev/null, /dev/zero, a regular file, a directory), a device path
// that vanishes, the poll-error path a device that goes away takes (on a pipe and a closed
// descriptor), and the two-device source naming the side that failed. The streaming path
// itself (S_FMT, REQBUFS, mmap, DQBUF) needs a real camera.
#include <gtest/gtest.h>

#include <fcntl.h>
#include <unistd.h>

#include <cstdio>

#include "capture_test_files.h"
#include "embedded_stereo/capture/side_by_side_device_source.h"
#include "embedded_stereo/capture/stereo_source_factory.h"
#include "embedded_stereo/capture/v4l2_device.h"

namespace embedded_stereo {
namespace {

Status openDevice(const std::string& path) {
  V4l2DeviceSettings settings;
  settings.path = path;
  V4l2Device device;
  const Status status = device.open(settings);
  EXPECT_FALSE(device.isOpen());  // released on failure
  return status;
}

void expectMessage(const Status& status, const std::string& words) {
  ASSERT_FALSE(status.ok()) << "expected: " << words;
  EXPECT_NE(status.message().find(words), std::string::npos) << status.message();
}

TEST(V4l2Device, NoSuchDevice) {
  expectMessage(openDevice("/dev/video_nonexistent"), "no such device /dev/video_nonexistent");
}

TEST(V4l2Device, CharacterDevicesThatAreNotCamerasAreRefused) {
  for (const char* path : {"/dev/null", "/dev/zero"}) {
    const Status status = openDevice(path);
    expectMessage(status, std::string(path) + " is not a video capture device");
    EXPECT_NE(status.message().find("VIDIOC_QUERYCAP"), std::string::npos) << status.message();
  }
}

TEST(V4l2Device, FilesAndDirectoriesAreRefused) {
  capture_test::TempDir dir;
  const std::string file = dir.file("video0");
  std::FILE* f = std::fopen(file.c_str(), "w");
  std::fputs("frames?", f);
  std::fclose(f);
  expectMessage(openDevice(file), file + " is not a video capture device");
  expectMessage(openDevice(dir.path()), "is not a video capture device");
}

TEST(V4l2Device, ADevicePathThatVanishes) {
  capture_test::TempDir dir;
  const std::string path = dir.file("video9");
  ASSERT_EQ(::symlink("/dev/null", path.c_str()), 0);
  expectMessage(openDevice(path), "is not a video capture device");
  ::unlink(path.c_str());  // unplugged: the node is gone
  expectMessage(openDevice(path), "no such device " + path);
}

TEST(V4l2Device, PollReportsADescriptorThatWentAway) {
  int fds[2];
  ASSERT_EQ(::pipe(fds), 0);
  expectMessage(waitForFrame(fds[0], 0.01, "/dev/videoX"), "no frame from /dev/videoX within");
  ::close(fds[1]);  // the other end gone: POLLHUP
  expectMessage(waitForFrame(fds[0], 0.5, "/dev/videoX"), "/dev/videoX went away");
  ::close(fds[0]);  // a closed descriptor: POLLNVAL
  expectMessage(waitForFrame(fds[0], 0.5, "/dev/videoX"), "/dev/videoX went away");
}

TEST(V4l2Device, UnopenedDeviceRefusesToDequeue) {
  V4l2Device device;
  V4l2Buffer buffer;
  expectMessage(device.dequeue(0.01, &buffer), "is not open");
}

TEST(V4l2StereoSource, NamesTheSideThatFailed) {
  StereoSourceOptions o;
  o.source = "v4l2";
  o.left_device = "/dev/video_nonexistent";
  o.right_device = "/dev/null";
  std::unique_ptr<StereoSource> source;
  ASSERT_TRUE(makeStereoSource(o, &source).ok());
  expectMessage(source->open(), "left camera: no such device /dev/video_nonexistent");
  o.left_device = "/dev/zero";
  ASSERT_TRUE(makeStereoSource(o, &source).ok());
  expectMessage(source->open(), "left camera: /dev/zero is not a video capture device");
  StereoFrame frame;
  expectMessage(source->grab(0.01, &frame), "is not open");
  source->close();
  source->close();  // twice is fine
}

TEST(SideBySideDeviceSource, RefusesWhatIsNotACamera) {
  StereoSourceOptions o;
  o.source = "side_by_side";
  o.device = "/dev/null";
  SideBySideDeviceSource source(o);
  expectMessage(source.open(), "/dev/null is not a video capture device");
  StereoFrame frame;
  expectMessage(source.grab(0.01, &frame), "is not open");
}

}  // namespace
}  // namespace embedded_stereo
