// A texture as the bytes of an image file, for clients: a JPEG file's own bytes, or a built-in
// procedural texture encoded, as JPEG for embedding in glTF or as PNG where every texel must
// be exact (the browser renderer's GET /textures/{name}). Needs no GL.
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

namespace litstream::render {

inline constexpr int kEmbeddedJpegQuality = 90;

// Throws std::runtime_error for a name that is neither built in nor a readable file.
std::vector<std::uint8_t> texture_jpeg(const std::filesystem::path& texture_dir,
                                       std::string_view name);

struct TextureBytes {
  std::string media_type;  // "image/png" (built in) or "image/jpeg" (a file)
  std::vector<std::uint8_t> bytes;
};

// The texels the renderer samples, exactly: a built-in texture as PNG, a file as it is (the
// renderer decodes the same bytes). Throws std::runtime_error like texture_jpeg.
TextureBytes texture_exact(const std::filesystem::path& texture_dir, std::string_view name);

}  // namespace litstream::render
