#include "synthetic_sequence.h"

#include <cmath>
#include <cstdlib>

namespace embedded_stereo {
namespace testing_support {

const char* toString(SyntheticFrameKind kind) {
  switch (kind) {
    case SyntheticFrameKind::kGood: return "good";
    case SyntheticFrameKind::kMismatchedSize: return "mismatched_size";
    case SyntheticFrameKind::kUnsupportedEncoding: return "unsupported_encoding";
    case SyntheticFrameKind::kZeroCameraInfo: return "zero_camera_info";
    case SyntheticFrameKind::kZeroBaseline: return "zero_baseline";
    case SyntheticFrameKind::kTooSmall: return "too_small";
  }
  return "unknown";
}

int64_t SyntheticSequence::stampNanoseconds(size_t i) const {
  const auto period_ns = static_cast<int64_t>(std::llround(1e9 / rate_hz));
  return static_cast<int64_t>(start_sec) * 1000000000LL + static_cast<int64_t>(i) * period_ns;
}

int SyntheticSequence::frameIndex(int64_t stamp_ns) const {
  const auto period_ns = static_cast<int64_t>(std::llround(1e9 / rate_hz));
  const int64_t offset = stamp_ns - static_cast<int64_t>(start_sec) * 1000000000LL;
  const int64_t i = (offset + period_ns / 2) / period_ns;
  if (offset < -1000000 || i < 0 || i >= static_cast<int64_t>(frames.size())) return -1;
  if (std::llabs(stamp_ns - stampNanoseconds(static_cast<size_t>(i))) > 1000000) return -1;
  return static_cast<int>(i);
}

int SyntheticSequence::goodFrames() const {
  int n = 0;
  for (SyntheticFrameKind k : frames) n += k == SyntheticFrameKind::kGood;
  return n;
}

int SyntheticSequence::lastBadFrame() const {
  for (int i = static_cast<int>(frames.size()) - 1; i >= 0; --i) {
    if (frames[i] != SyntheticFrameKind::kGood) return i;
  }
  return -1;
}

SyntheticSequence makeSyntheticSequence(int lead_good, int bad_rounds, int tail_good,
                                        double rate_hz) {
  SyntheticSequence seq;
  seq.rate_hz = rate_hz;
  seq.frames.assign(lead_good, SyntheticFrameKind::kGood);
  for (int round = 0; round < bad_rounds; ++round) {
    for (SyntheticFrameKind bad :
         {SyntheticFrameKind::kMismatchedSize, SyntheticFrameKind::kUnsupportedEncoding,
          SyntheticFrameKind::kZeroCameraInfo, SyntheticFrameKind::kZeroBaseline,
          SyntheticFrameKind::kTooSmall}) {
      seq.frames.push_back(bad);
      seq.frames.push_back(SyntheticFrameKind::kGood);
    }
  }
  seq.frames.insert(seq.frames.end(), tail_good, SyntheticFrameKind::kGood);
  return seq;
}

}  // namespace testing_support
}  // namespace embedded_stereo
