// PNG files with libpng: RGBA8 pixels, optionally stored bottom-up (as GL reads them back).
#pragma once

#include <cstdint>
#include <filesystem>

namespace litstream::encode {

// Writes an 8-bit RGBA PNG. Throws std::runtime_error naming the file on any failure.
void write_png(const std::filesystem::path& file, const std::uint8_t* rgba, int width, int height,
               bool bottom_up);

}  // namespace litstream::encode
