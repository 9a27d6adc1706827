// Frames in the device's SRAM: two 8-bit pixels a 16-bit word, the even column in the low
// byte, rows of (width + 1) / 2 words (the last word of an odd row holds one pixel). The
// core's input bands and the camera interfaces' frame buffers are laid out alike.
#pragma once

#include <cstdint>
#include <cstring>

namespace embedded_stereo {
namespace fpga {

// Words of a row `width` pixels wide.
inline int rowWords(int width) { return (width + 1) / 2; }

// An 8-bit row -> its words: on a little-endian host, the row's bytes as they are.
inline void packRow(const uint8_t* pixels, int width, uint16_t* words) {
  const int pairs = width / 2;
#if defined(__BYTE_ORDER__) && __BYTE_ORDER__ == __ORDER_LITTLE_ENDIAN__
  std::memcpy(words, pixels, static_cast<size_t>(pairs) * 2);
#else
  for (int i = 0; i < pairs; ++i) words[i] = static_cast<uint16_t>(pixels[2 * i] | (pixels[2 * i + 1] << 8));
#endif
  if (width % 2) words[pairs] = pixels[width - 1];
}

// Words -> the 8-bit row (the inverse of packRow()).
inline void unpackRow(const uint16_t* words, int width, uint8_t* pixels) {
  const int pairs = width / 2;
#if defined(__BYTE_ORDER__) && __BYTE_ORDER__ == __ORDER_LITTLE_ENDIAN__
  std::memcpy(pixels, words, static_cast<size_t>(pairs) * 2);
#else
  for (int i = 0; i < pairs; ++i) {
    pixels[2 * i] = static_cast<uint8_t>(words[i] & 0xFF);
    pixels[2 * i + 1] = static_cast<uint8_t>(words[i] >> 8);
  }
#endif
  if (width % 2) pixels[width - 1] = static_cast<uint8_t>(words[pairs] & 0xFF);
}

}  // namespace fpga
}  // namespace embedded_stereo
