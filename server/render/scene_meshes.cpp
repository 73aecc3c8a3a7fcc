// Mesh sizes and names per MeshKind (see scene_meshes.hpp).
#include "render/scene_meshes.hpp"

#include <stdexcept>

namespace litstream::render {

// Vertex counts matter on a software rasteriser, whose vertex stage is not threaded.
MeshData mesh_data(MeshKind kind) {
  switch (kind) {
    case MeshKind::Sphere: return make_sphere(96, 72);
    case MeshKind::MediumSphere: return make_sphere(48, 32);
    case MeshKind::Cube: return make_cube(16);
    case MeshKind::Torus: return make_torus(1.1f, 0.45f, 96, 48);
    case MeshKind::SmallSphere: return make_sphere(24, 16);
    case MeshKind::SmallCube: return make_cube(4);
  }
  throw std::logic_error("unknown MeshKind");
}

std::string_view mesh_name(MeshKind kind) {
  switch (kind) {
    case MeshKind::Sphere: return "sphere";
    case MeshKind::MediumSphere: return "medium_sphere";
    case MeshKind::Cube: return "cube";
    case MeshKind::Torus: return "torus";
    case MeshKind::SmallSphere: return "small_sphere";
    case MeshKind::SmallCube: return "small_cube";
  }
  throw std::logic_error("unknown MeshKind");
}

}  // namespace litstream::render
