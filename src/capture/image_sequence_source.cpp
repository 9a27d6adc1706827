#include "embedded_stereo/capture/image_sequence_source.h"

#include <fstream>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "embedded_stereo/capture/capture_clock.h"
#include "embedded_stereo/capture/image_pattern.h"

namespace embedded_stereo {
namespace {
std::string sizeText(const cv::Mat& m) { return std::to_string(m.cols) + "x" + std::to_string(m.rows); }
}  // namespace

Status ImageSequenceSource::readImage(const std::string& path, cv::Mat* decoded, cv::Mat* image,
                                      std::string* encoding) {
  std::ifstream file(path, std::ios::binary | std::ios::ate);
  if (!file) return Status::Error("cannot read " + path);
  const std::streamsize bytes = file.tellg();
  file.seekg(0);
  file_buffer_.resize(size_t(bytes > 0 ? bytes : 0));  // keeps its capacity between frames
  if (bytes <= 0 || !file.read(reinterpret_cast<char*>(file_buffer_.data()), bytes)) {
    return Status::Error("cannot read " + path);
  }
  try {
    cv::imdecode(file_buffer_, cv::IMREAD_UNCHANGED, decoded);
  } catch (const cv::Exception& e) {
    return Status::Error(path + " is not a readable image: " + e.what());
  }
  if (decoded->empty()) return Status::Error(path + " is not a readable image");
  if (decoded->type() == CV_8UC1) {
    *encoding = "mono8";
  } else if (decoded->type() == CV_16UC1) {
    *encoding = "mono16";
  } else if (decoded->type() == CV_8UC3) {
    *encoding = "bgr8";
  } else if (decoded->type() == CV_8UC4) {
    cv::Mat* converted = decoded == &left_decoded_ ? &left_converted_ : &right_converted_;
    cv::cvtColor(*decoded, *converted, cv::COLOR_BGRA2BGR);
    *image = *converted;
    *encoding = "bgr8";
    return Status::Ok();
  } else {
    return Status::Error(path + ": unsupported image type (use 8-bit grey or colour, or 16-bit grey)");
  }
  *image = *decoded;
  return Status::Ok();
}

Status ImageSequenceSource::open() {
  close();
  Status status = expandImagePattern(options_.left_pattern, options_.start_index, &left_paths_);
  if (!status) return Status::Error("left_pattern: " + status.message());
  status = expandImagePattern(options_.right_pattern, options_.start_index, &right_paths_);
  if (!status) return Status::Error("right_pattern: " + status.message());
  if (left_paths_.size() != right_paths_.size()) {
    return Status::Error("left_pattern '" + options_.left_pattern + "' names " +
                         std::to_string(left_paths_.size()) + " files but right_pattern '" +
                         options_.right_pattern + "' names " + std::to_string(right_paths_.size()) + " files" +
                         ": the sequences must pair up");
  }
  cv::Mat left, right;
  std::string left_encoding, right_encoding;
  status = readImage(left_paths_[0], &left_decoded_, &left, &left_encoding);
  if (status) status = readImage(right_paths_[0], &right_decoded_, &right, &right_encoding);
  if (!status) return status;
  if (left.size() != right.size() || left_encoding != right_encoding) {
    return Status::Error("first pair differs: " + left_paths_[0] + " is " + sizeText(left) + " " +
                         left_encoding + ", " + right_paths_[0] + " is " + sizeText(right) + " " +
                         right_encoding);
  }
  size_ = left.size();
  encoding_ = left_encoding;
  next_ = 0;
  finished_ = false;
  opened_ = true;
  statistics_ = StereoSourceStatistics();
  pacer_.start(options_.rate);
  return Status::Ok();
}

Status ImageSequenceSource::grab(double timeout_s, StereoFrame* frame) {
  if (!opened_) return Status::Error(describe() + " is not open");
  if (finished_) return Status::Error(describe() + ": end of the sequence (loop is off)");
  if (!pacer_.waitForNext(timeout_s)) {
    return Status::Error(describe() + ": no pair due within the timeout (rate " +
                         std::to_string(options_.rate) + " Hz)");
  }
  const int64_t stamp_ns = wallTimeNowNs();  // the pair's delivery time, before reading it
  const size_t index = next_;
  next_ = next_ + 1 < left_paths_.size() ? next_ + 1 : 0;
  if (next_ == 0 && !options_.loop) finished_ = true;
  std::string left_encoding, right_encoding;
  Status status = readImage(left_paths_[index], &left_decoded_, &frame->left, &left_encoding);
  if (status) status = readImage(right_paths_[index], &right_decoded_, &frame->right, &right_encoding);
  if (status && (frame->left.size() != size_ || frame->right.size() != size_ ||
                 left_encoding != encoding_ || right_encoding != encoding_)) {
    status = Status::Error("pair " + std::to_string(index) + " (" + left_paths_[index] + " " +
                           sizeText(frame->left) + " " + left_encoding + ", " + right_paths_[index] +
                           " " + sizeText(frame->right) + " " + right_encoding +
                           ") differs from the first pair (" + std::to_string(size_.width) + "x" +
                           std::to_string(size_.height) + " " + encoding_ + ")");
  }
  if (!status) {
    ++statistics_.decode_errors;
    return status;
  }
  frame->encoding = encoding_;
  frame->left_stamp_ns = frame->right_stamp_ns = stamp_ns;
  frame->sequence = statistics_.delivered++;
  return Status::Ok();
}

void ImageSequenceSource::close() {
  opened_ = false;
  finished_ = false;
}

std::string ImageSequenceSource::describe() const {
  return "files " + options_.left_pattern + " + " + options_.right_pattern;
}

}  // namespace embedded_stereo
