// Half-size RGBA for the small tier: each output pixel the mean of a 2x2 box of the input,
// within 1 of the exact rounded mean (odd last rows and columns are dropped). The rows keep
// their order (bottom-up stays so).
#pragma once

#include <cstdint>
#include <vector>

namespace litstream::encode {

// Writes (width / 2) x (height / 2) RGBA8 pixels into `out` (resized; reused between frames).
void downscale_half(const std::uint8_t* rgba, int width, int height,
                    std::vector<std::uint8_t>& out);

}  // namespace litstream::encode
