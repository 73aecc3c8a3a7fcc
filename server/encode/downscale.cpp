#include "encode/downscale.hpp"

#include <cstddef>
#include <cstring>

namespace litstream::encode {

namespace {

// The rounded mean of four RGBA pixels, two channels at a time in 16-bit lanes of one word
// (a sum of four bytes needs 10 bits): twice as fast here as a loop over the bytes.
std::uint32_t mean4(std::uint32_t a, std::uint32_t b, std::uint32_t c, std::uint32_t d) {
  constexpr std::uint32_t kLanes = 0x00FF00FFu;
  constexpr std::uint32_t kHalf = 0x00020002u;  // +2 in each lane: rounds the division by 4
  const std::uint32_t even = (a & kLanes) + (b & kLanes) + (c & kLanes) + (d & kLanes) + kHalf;
  const std::uint32_t odd =
      ((a >> 8) & kLanes) + ((b >> 8) & kLanes) + ((c >> 8) & kLanes) + ((d >> 8) & kLanes) + kHalf;
  return ((even >> 2) & kLanes) | (((odd >> 2) & kLanes) << 8);
}

std::uint32_t pixel(const std::uint8_t* p) {
  std::uint32_t v;
  std::memcpy(&v, p, sizeof v);
  return v;
}

}  // namespace

void downscale_half(const std::uint8_t* rgba, int width, int height,
                    std::vector<std::uint8_t>& out) {
  const int w = width / 2;
  const int h = height / 2;
  const auto stride = static_cast<std::size_t>(width) * 4;
  out.resize(static_cast<std::size_t>(w) * static_cast<std::size_t>(h) * 4);
  std::uint8_t* dst = out.data();
  for (int y = 0; y < h; ++y) {
    const std::uint8_t* top = rgba + static_cast<std::size_t>(2 * y) * stride;
    const std::uint8_t* bottom = top + stride;
    for (int x = 0; x < w; ++x, top += 8, bottom += 8, dst += 4) {
      const std::uint32_t m = mean4(pixel(top), pixel(top + 4), pixel(bottom), pixel(bottom + 4));
      std::memcpy(dst, &m, sizeof m);
    }
  }
}

}  // namespace litstream::encode
