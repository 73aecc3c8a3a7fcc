// A texture as JPEG bytes, for embedding: a JPEG file's own bytes, or a built-in procedural
// texture encoded with TurboJPEG. Needs no GL.
#pragma once

#include <cstdint>
#include <filesystem>
#include <string_view>
#include <vector>

namespace litstream::render {

inline constexpr int kEmbeddedJpegQuality = 90;

// Throws std::runtime_error for a name that is neither built in nor a readable file.
std::vector<std::uint8_t> texture_jpeg(const std::filesystem::path& texture_dir,
                                       std::string_view name);

}  // namespace litstream::render
