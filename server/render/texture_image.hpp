// Texture pixels on the CPU: the built-in procedural textures and JPEG files decoded with
// TurboJPEG (size-limited). Row 0 is the top of the image. Needs no GL.
#pragma once

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string_view>
#include <vector>

namespace litstream::render {

struct TextureImage {
  int width = 0;
  int height = 0;
  std::vector<std::uint8_t> rgba;  // width * height * 4
};

inline constexpr int kMaxTextureSize = 4096;  // per side

// The built-in texture of that name ("checker", "white", "bricks", "earth"), or nothing.
std::optional<TextureImage> procedural_texture(std::string_view name);

// Decodes a JPEG file to RGBA. Throws std::runtime_error naming the file when it cannot be
// read or decoded, or when it is larger than max_size x max_size (naming its size).
TextureImage load_jpeg_texture(const std::filesystem::path& file, int max_size = kMaxTextureSize);

}  // namespace litstream::render
