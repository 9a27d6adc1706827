// The `files` source for image-pair sequences: left and right images named by two globs or
// printf patterns (include/embedded_stereo/capture/image_pattern.h), played at a rate, looped
// or once. Stamps are the wall time of delivery.
#pragma once

#include <string>
#include <vector>

#include "embedded_stereo/capture/playback_pacer.h"
#include "embedded_stereo/capture/stereo_source.h"
#include "embedded_stereo/capture/stereo_source_options.h"

namespace embedded_stereo {

class ImageSequenceSource : public StereoSource {
 public:
  // Uses left_pattern, right_pattern, start_index, rate and loop of `options`.
  explicit ImageSequenceSource(const StereoSourceOptions& options) : options_(options) {}

  // Expands both patterns; refuses different counts, and a first pair of different sizes or
  // encodings.
  Status open() override;
  // The next pair, paced at `rate`. Images are mono8 (grey), mono16 (16-bit grey) or bgr8
  // (colour, alpha dropped); every pair must have the first pair's size and encoding.
  Status grab(double timeout_s, StereoFrame* frame) override;
  void close() override;
  std::string describe() const override;
  StereoSourceStatistics statistics() const override { return statistics_; }
  bool finished() const override { return finished_; }
  bool recorded() const override { return true; }

  size_t pairCount() const { return left_paths_.size(); }

 private:
  // Reads the image at `path` into `image` (decoded in `decoded`, reused) with its encoding.
  Status readImage(const std::string& path, cv::Mat* decoded, cv::Mat* image, std::string* encoding);

  StereoSourceOptions options_;
  std::vector<std::string> left_paths_, right_paths_;
  size_t next_ = 0;
  bool opened_ = false, finished_ = false;
  cv::Size size_;
  std::string encoding_;
  PlaybackPacer pacer_;
  std::vector<uchar> file_buffer_;
  cv::Mat left_decoded_, right_decoded_, left_converted_, right_converted_;
  StereoSourceStatistics statistics_;
};

}  // namespace embedded_stereo
