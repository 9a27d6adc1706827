// Temporary directories and marked test images for the capture tests.
#pragma once

#include <stdlib.h>
#include <unistd.h>

#include <cstdio>
#include <string>

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

namespace embedded_stereo {
namespace capture_test {

// A fresh directory under /tmp, removed with its files by the destructor.
class TempDir {
 public:
  TempDir() {
    char name[] = "/tmp/embedded_stereo_capture_XXXXXX";
    path_ = ::mkdtemp(name) ? name : "";
  }
  ~TempDir() {
    if (!path_.empty()) std::system(("rm -rf '" + path_ + "'").c_str());
  }
  const std::string& path() const { return path_; }
  std::string file(const std::string& name) const { return path_ + "/" + name; }

 private:
  std::string path_;
};

// A textured colour image whose top-left 8x8 block holds `mark` (grey level), so that the
// order of frames can be read back.
inline cv::Mat markedImage(int rows, int cols, int mark, unsigned seed) {
  // Smooth, high-contrast texture (JPEG-friendly): random values on a coarse grid, upsampled.
  cv::Mat coarse(rows / 8 + 2, cols / 8 + 2, CV_8UC3), image;
  cv::RNG rng(seed);
  rng.fill(coarse, cv::RNG::UNIFORM, 0, 256);
  cv::resize(coarse, image, cv::Size(cols, rows), 0, 0, cv::INTER_LINEAR);
  image(cv::Rect(0, 0, 8, 8)).setTo(cv::Scalar::all(mark));
  return image;
}

inline int readMark(const cv::Mat& image) {
  return int(cv::mean(image(cv::Rect(1, 1, 6, 6)))[0] + 0.5);
}

}  // namespace capture_test
}  // namespace embedded_stereo
