// The CPU mesh of each MeshKind and its name: one place, so the renderer's GPU meshes and the
// glTF export (scene_gltf.hpp) hold the same vertices.
#pragma once

#include <string_view>

#include "render/mesh_data.hpp"
#include "render/scene_layout.hpp"

namespace litstream::render {

MeshData mesh_data(MeshKind kind);
std::string_view mesh_name(MeshKind kind);  // "sphere", "small_cube", ...
// The slices round a sphere mesh's axis, as mesh_data() makes it; 0 for the other meshes.
int sphere_slices(MeshKind kind);

}  // namespace litstream::render
