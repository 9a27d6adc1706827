// The frame sequence of the synthetic rostests (ROS-free): good stereo frames with bad ones
// interleaved, each kind of bad input the pipeline must skip without dying.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace embedded_stereo {
namespace testing_support {

// What a frame of the sequence is.
enum class SyntheticFrameKind {
  kGood,                 // the rendered pair with its calibration (left/right frame_ids differ)
  kMismatchedSize,       // right image (and its camera_info) 16 columns narrower than the left
  kUnsupportedEncoding,  // both images 32FC1
  kZeroCameraInfo,       // both camera_infos all zero (default-constructed, as uncalibrated)
  kZeroBaseline,         // right P[3] = 0
  kTooSmall,             // 6x4 images (smaller than any window) with matching camera_infos
};

// Name of a kind ("good", "mismatched_size", ...), for messages.
const char* toString(SyntheticFrameKind kind);

// A sequence of frames stamped at a fixed rate.
struct SyntheticSequence {
  std::vector<SyntheticFrameKind> frames;
  double rate_hz = 10.0;      // frames per second of the stamps
  uint32_t start_sec = 1000;  // stamp of frame 0, seconds (nanoseconds 0)

  // Stamp of frame i, nanoseconds since the epoch.
  int64_t stampNanoseconds(size_t i) const;
  // Frame index of a stamp, or -1 if no frame has it (within 1 ms).
  int frameIndex(int64_t stamp_ns) const;
  // Number of good frames, and the index of the last bad frame (-1 if none).
  int goodFrames() const;
  int lastBadFrame() const;
};

// `lead_good` good frames, then `bad_rounds` rounds of every bad kind each followed by a good
// frame, then `tail_good` good frames; stamped at rate_hz.
SyntheticSequence makeSyntheticSequence(int lead_good, int bad_rounds, int tail_good,
                                        double rate_hz);

}  // namespace testing_support
}  // namespace embedded_stereo
