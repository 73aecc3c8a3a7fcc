#include "encode/downscale.hpp"

#include <cstddef>
#include <cstring>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

namespace litstream::encode {

namespace {

// The rounded mean of four RGBA pixels, two channels at a time in 16-bit lanes of one word
// (a sum of four bytes needs 10 bits): for the last pixels of a row, or without SSE2.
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

// Four output pixels from eight of each row: the mean of two rows' means (pavgb, which rounds
// up: within 1 of the exact mean), eight times the scalar loop's speed. False: no SSE2 here.
#if defined(__SSE2__)
void four_pixels(const std::uint8_t* top, const std::uint8_t* bottom, std::uint8_t* dst) {
  const auto load = [](const std::uint8_t* p) {
    return _mm_loadu_si128(reinterpret_cast<const __m128i*>(p));
  };
  const __m128i a = _mm_avg_epu8(load(top), load(bottom));            // pixels 0-3
  const __m128i b = _mm_avg_epu8(load(top + 16), load(bottom + 16));  // pixels 4-7
  // Even pixels (0, 2, 4, 6) and odd ones (1, 3, 5, 7), each as one vector.
  const __m128 fa = _mm_castsi128_ps(a), fb = _mm_castsi128_ps(b);
  const __m128i even = _mm_castps_si128(_mm_shuffle_ps(fa, fb, _MM_SHUFFLE(2, 0, 2, 0)));
  const __m128i odd = _mm_castps_si128(_mm_shuffle_ps(fa, fb, _MM_SHUFFLE(3, 1, 3, 1)));
  _mm_storeu_si128(reinterpret_cast<__m128i*>(dst), _mm_avg_epu8(even, odd));
}
constexpr bool kVector = true;
#else
void four_pixels(const std::uint8_t*, const std::uint8_t*, std::uint8_t*) {}
constexpr bool kVector = false;
#endif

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
    int x = 0;
    if (kVector)
      for (; x + 4 <= w; x += 4, top += 32, bottom += 32, dst += 16) four_pixels(top, bottom, dst);
    for (; x < w; ++x, top += 8, bottom += 8, dst += 4) {
      const std::uint32_t m = mean4(pixel(top), pixel(top + 4), pixel(bottom), pixel(bottom + 4));
      std::memcpy(dst, &m, sizeof m);
    }
  }
}

}  // namespace litstream::encode
