// PNG images with libpng, in memory or as files: RGBA8 pixels, optionally stored bottom-up (as GL
// reads them back).
#pragma once

#include <cstdint>
#include <filesystem>
#include <vector>

namespace litstream::encode {

// An 8-bit RGBA PNG in memory. Throws std::runtime_error on any failure.
std::vector<std::uint8_t> encode_png(const std::uint8_t* rgba, int width, int height,
                                     bool bottom_up);

// Writes an 8-bit RGBA PNG. Throws std::runtime_error naming the file on any failure.
void write_png(const std::filesystem::path& file, const std::uint8_t* rgba, int width, int height,
               bool bottom_up);

}  // namespace litstream::encode
