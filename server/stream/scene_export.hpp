// The scene of a room as a glTF binary, for the API layer, which does not see the renderer
// (render/scene_gltf.hpp does the work, on the caller's thread: no GL, no render thread).
#pragma once

#include <cstdint>
#include <filesystem>
#include <vector>

#include "params/params.hpp"

namespace litstream::stream {

// Throws std::runtime_error when the texture cannot be found or read.
std::vector<std::uint8_t> scene_glb(const params::Params& params, double t,
                                    const std::filesystem::path& texture_dir);

}  // namespace litstream::stream
