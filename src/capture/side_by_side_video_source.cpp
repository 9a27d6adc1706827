#include "embedded_stereo/capture/side_by_side_video_source.h"

#include <sys/stat.h>

#include "embedded_stereo/capture/capture_clock.h"
#include "embedded_stereo/capture/side_by_side_split.h"

namespace embedded_stereo {

Status SideBySideVideoSource::openCapture() {
  capture_.release();
  struct stat st {};
  if (::stat(options_.video.c_str(), &st) != 0 || !S_ISREG(st.st_mode)) {
    return Status::Error("video " + options_.video + " is not a file");
  }
  try {
    // OpenCV's own MJPEG AVI reader first (no external backend, quiet and quick to refuse),
    // then any backend built in (ffmpeg, GStreamer) for other formats.
    if (!capture_.open(options_.video, cv::CAP_OPENCV_MJPEG)) capture_.open(options_.video, cv::CAP_ANY);
  } catch (const cv::Exception& e) {
    return Status::Error("video " + options_.video + " cannot be opened: " + e.what());
  }
  if (!capture_.isOpened()) {
    return Status::Error("video " + options_.video + " cannot be opened (missing, or a format no "
                         "OpenCV video backend here reads)");
  }
  return Status::Ok();
}

Status SideBySideVideoSource::readFrame() {
  if (capture_.read(frame_) && !frame_.empty()) return Status::Ok();
  if (!options_.loop) {
    finished_ = true;
    return Status::Error(describe() + ": end of the video (loop is off)");
  }
  Status status = openCapture();
  if (!status) return status;
  if (!capture_.read(frame_) || frame_.empty()) {
    return Status::Error(describe() + ": no frame after reopening the video");
  }
  return Status::Ok();
}

Status SideBySideVideoSource::open() {
  close();
  Status status = openCapture();
  if (!status) return status;
  if (!capture_.read(frame_) || frame_.empty()) {
    close();
    return Status::Error("video " + options_.video + " has no frame that can be decoded");
  }
  cv::Mat left, right;
  status = splitSideBySide(frame_, &left, &right);
  if (!status) {
    close();
    return Status::Error("video " + options_.video + ": " + status.message());
  }
  pending_ = true;
  statistics_ = StereoSourceStatistics();
  pacer_.start(options_.rate);
  return Status::Ok();
}

Status SideBySideVideoSource::grab(double timeout_s, StereoFrame* frame) {
  if (!capture_.isOpened()) return Status::Error(describe() + " is not open");
  if (finished_) return Status::Error(describe() + ": end of the video (loop is off)");
  if (!pacer_.waitForNext(timeout_s)) {
    return Status::Error(describe() + ": no pair due within the timeout (rate " +
                         std::to_string(options_.rate) + " Hz)");
  }
  const int64_t stamp_ns = wallTimeNowNs();  // the pair's delivery time, before reading it
  if (!pending_) {
    Status status = readFrame();
    if (!status) return status;
  }
  pending_ = false;
  if (frame_.type() != CV_8UC3) {
    ++statistics_.decode_errors;
    return Status::Error(describe() + ": frame is not 8-bit colour");
  }
  Status status = splitSideBySide(frame_, &frame->left, &frame->right);
  if (!status) {
    ++statistics_.decode_errors;
    return Status::Error(describe() + ": " + status.message());
  }
  frame->encoding = "bgr8";
  frame->left_stamp_ns = frame->right_stamp_ns = stamp_ns;
  frame->sequence = statistics_.delivered++;
  return Status::Ok();
}

void SideBySideVideoSource::close() {
  capture_.release();
  pending_ = false;
  finished_ = false;
}

}  // namespace embedded_stereo
