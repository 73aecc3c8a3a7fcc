// One MeshData as a glTF mesh: the standard attributes plus the deformation's own, named with
// a leading underscore as glTF asks of application-specific semantics.
#pragma once

#include <string_view>

#include "render/glb_writer.hpp"
#include "render/mesh_data.hpp"

namespace litstream::render {

// Attribute names beyond POSITION, NORMAL, TEXCOORD_0 (shaders/scene.vert: aTangent,
// aCurvature, aWeight).
inline constexpr const char* kTangentAttribute = "_TANGENT_U";
inline constexpr const char* kCurvatureAttribute = "_CURVATURE";
inline constexpr const char* kWeightAttribute = "_WAVE_WEIGHT";

// Adds the mesh (one interleaved vertex bufferView, one index bufferView) with `material`;
// returns its index in "meshes".
int add_gltf_mesh(GlbWriter& glb, const MeshData& mesh, std::string_view name, int material);

}  // namespace litstream::render
