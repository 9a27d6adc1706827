// Fixed-point affine rectification (see affine_rectifier.h).
#include "embedded_stereo/core/rectification/affine_rectifier.h"

#include <cmath>
#include <limits>
#include <string>

namespace embedded_stereo {
namespace {

constexpr int32_t kOutside = std::numeric_limits<int32_t>::min();
constexpr int kOne = 1 << kAffineFractionBits;
constexpr uint32_t kMask = kOne - 1;
constexpr int kMaxSide = 1 << 15;            // fixed-point coordinates stay far inside int32
constexpr int64_t kMaxPixels = int64_t(1) << 26;  // 64 Mi pixels

// Rows [begin, end) of `rectified` from `raw`: T the channel type, C the channel count.
template <typename T, int C>
class AffineRows : public cv::ParallelLoopBody {
 public:
  AffineRows(const cv::Mat& raw, cv::Mat& rectified, const int32_t* map_x, const int32_t* map_y)
      : raw_(raw), rectified_(rectified), map_x_(map_x), map_y_(map_y) {}

  void operator()(const cv::Range& rows) const override {
    const int width = rectified_.cols;
    const int last_x = raw_.cols - 1, last_y = raw_.rows - 1;
    for (int y = rows.start; y < rows.end; ++y) {
      T* out = rectified_.ptr<T>(y);
      const int32_t* mx = map_x_ + static_cast<size_t>(y) * width;
      const int32_t* my = map_y_ + static_cast<size_t>(y) * width;
      for (int x = 0; x < width; ++x, out += C) {
        const int32_t sx = mx[x];
        if (sx == kOutside) {
          for (int c = 0; c < C; ++c) out[c] = 0;
          continue;
        }
        const int32_t sy = my[x];
        const int x0 = sx >> kAffineFractionBits, y0 = sy >> kAffineFractionBits;
        const uint32_t fx = static_cast<uint32_t>(sx) & kMask, fy = static_cast<uint32_t>(sy) & kMask;
        // On the last column / row the fraction is 0: the neighbour beyond has weight 0.
        const int dx = x0 < last_x ? C : 0;
        const T* r0 = raw_.ptr<T>(y0) + x0 * C;
        const T* r1 = y0 < last_y ? raw_.ptr<T>(y0 + 1) + x0 * C : r0;
        const uint32_t w00 = (kOne - fx) * (kOne - fy), w01 = fx * (kOne - fy);
        const uint32_t w10 = (kOne - fx) * fy, w11 = fx * fy;
        for (int c = 0; c < C; ++c) {
          // At most 65535 * 2^16 + 2^15 < 2^32: exact in 32 bits for 16-bit pixels too.
          const uint32_t sum = w00 * r0[c] + w01 * r0[c + dx] + w10 * r1[c] + w11 * r1[c + dx];
          out[c] = static_cast<T>((sum + (1u << (2 * kAffineFractionBits - 1))) >> (2 * kAffineFractionBits));
        }
      }
    }
  }

 private:
  const cv::Mat& raw_;
  cv::Mat& rectified_;
  const int32_t* map_x_;
  const int32_t* map_y_;
};

template <typename T, int C>
void applyRows(const cv::Mat& raw, cv::Mat& rectified, const int32_t* map_x, const int32_t* map_y) {
  const AffineRows<T, C> body(raw, rectified, map_x, map_y);
  // About 16 rows per stripe: few enough stripes for little overhead, enough for balance.
  cv::parallel_for_(cv::Range(0, rectified.rows), body, std::max(1.0, rectified.rows / 16.0));
}

bool overlaps(const cv::Mat& a, const cv::Mat& b) {
  return a.datastart != nullptr && b.datastart != nullptr && a.datastart < b.dataend &&
         b.datastart < a.dataend;
}

std::string sizeText(const cv::Size& size) {
  return std::to_string(size.width) + "x" + std::to_string(size.height);
}

}  // namespace

Status AffineRectifier::configure(const AffineCorrection& correction, const cv::Size& size) {
  if (size.width <= 0 || size.height <= 0) {
    return Status::Error("affine rectifier: image size " + sizeText(size) + " is empty");
  }
  if (size.width >= kMaxSide || size.height >= kMaxSide ||
      int64_t(size.width) * size.height > kMaxPixels) {
    return Status::Error("affine rectifier: image size " + sizeText(size) +
                         " is too large (sides below 32768, at most 64 Mi pixels)");
  }
  const Status plausible = checkAffineCorrection(correction, size);
  if (!plausible.ok()) return plausible;

  const cv::Matx23d m = affineInverseMatrix(correction, size);
  const size_t pixels = static_cast<size_t>(size.width) * size.height;
  map_x_.assign(pixels, 0);
  map_y_.assign(pixels, 0);
  const double one = kOne;
  const int64_t max_x = int64_t(size.width - 1) * kOne, max_y = int64_t(size.height - 1) * kOne;
  for (int y = 0; y < size.height; ++y) {
    for (int x = 0; x < size.width; ++x) {
      const size_t i = static_cast<size_t>(y) * size.width + x;
      // Source position rounded to the nearest 1/256 pixel (halves away from zero).
      const int64_t sx = std::llround((m(0, 0) * x + m(0, 1) * y + m(0, 2)) * one);
      const int64_t sy = std::llround((m(1, 0) * x + m(1, 1) * y + m(1, 2)) * one);
      if (sx < 0 || sy < 0 || sx > max_x || sy > max_y) {
        map_x_[i] = kOutside;
        map_y_[i] = 0;
      } else {
        map_x_[i] = static_cast<int32_t>(sx);
        map_y_[i] = static_cast<int32_t>(sy);
      }
    }
  }
  correction_ = correction;
  size_ = size;
  return Status::Ok();
}

Status AffineRectifier::apply(const cv::Mat& raw, cv::Mat* rectified) const {
  if (!configured()) return Status::Error("affine rectifier: not configured (call configure first)");
  if (rectified == nullptr) return Status::Error("affine rectifier: no output image given");
  if (raw.empty()) return Status::Error("affine rectifier: the input image is empty");
  if (raw.size() != size_) {
    return Status::Error("affine rectifier: the image is " + sizeText(raw.size()) +
                         " but the rectifier is configured for " + sizeText(size_));
  }
  const int type = raw.type();
  if (type != CV_8UC1 && type != CV_8UC3 && type != CV_8UC4 && type != CV_16UC1) {
    return Status::Error("affine rectifier: unsupported image type " + cv::typeToString(type) +
                         " (mono8, bgr8, bgra8 or mono16 expected)");
  }
  rectified->create(size_, type);  // reallocates (so no longer shares) unless size and type match
  if (overlaps(raw, *rectified)) {
    return Status::Error("affine rectifier: the output shares memory with the input");
  }
  const int32_t* mx = map_x_.data();
  const int32_t* my = map_y_.data();
  switch (type) {
    case CV_8UC1: applyRows<uint8_t, 1>(raw, *rectified, mx, my); break;
    case CV_8UC3: applyRows<uint8_t, 3>(raw, *rectified, mx, my); break;
    case CV_8UC4: applyRows<uint8_t, 4>(raw, *rectified, mx, my); break;
    default: applyRows<uint16_t, 1>(raw, *rectified, mx, my); break;
  }
  return Status::Ok();
}

}  // namespace embedded_stereo
