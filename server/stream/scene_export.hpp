// The scene of a room for the API layer, which does not see the renderer: as a glTF binary, and
// each texture's exact texels (render/scene_gltf.hpp and render/texture_bytes.hpp do the
// work, on the caller's thread: no GL, no render thread).
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "params/params.hpp"

namespace litstream::stream {

// Throws std::runtime_error when the texture cannot be found or read.
std::vector<std::uint8_t> scene_glb(const params::Params& params, double t,
                                    const std::filesystem::path& texture_dir);

// A texture as the renderer samples it: PNG (built in) or the JPEG file as it is. Throws
// std::runtime_error when it cannot be found or read.
struct TextureFile {
  std::string media_type;
  std::vector<std::uint8_t> bytes;
};
TextureFile texture_file(const std::filesystem::path& texture_dir, std::string_view name);

}  // namespace litstream::stream
