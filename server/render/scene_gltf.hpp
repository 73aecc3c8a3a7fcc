// The scene at animation time t as a glTF 2.0 binary (GLB): meshes with the deformation's
// attributes, the texture as embedded JPEG, the nodes at t, the camera, the light
// (KHR_lights_punctual) and the Phong parameters as extras (docs/api.md). CPU only, no GL.
#pragma once

#include <cstdint>
#include <filesystem>
#include <vector>

#include "params/params.hpp"

namespace litstream::render {

// Deterministic: the same parameters and t give the same bytes. Throws std::runtime_error
// when params.texture is neither built in nor a file of texture_dir.
std::vector<std::uint8_t> scene_glb(const params::Params& params, double t,
                                    const std::filesystem::path& texture_dir);

}  // namespace litstream::render
