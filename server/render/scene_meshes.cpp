// Mesh sizes and names per MeshKind (see scene_meshes.hpp).
#include "render/scene_meshes.hpp"

#include <stdexcept>

namespace litstream::render {

// Vertex counts matter on a software rasteriser, whose vertex stage is not threaded.
int sphere_slices(MeshKind kind) {
  switch (kind) {
    case MeshKind::Sphere: return 96;
    case MeshKind::MediumSphere: return 48;
    case MeshKind::SmallSphere: return 24;
    case MeshKind::SmallerSphere: return 16;
    case MeshKind::SmallestSphere: return 12;
    default: return 0;
  }
}

MeshData mesh_data(MeshKind kind) {
  switch (kind) {
    case MeshKind::Sphere: return make_sphere(96, 72);
    case MeshKind::MediumSphere: return make_sphere(48, 32);
    case MeshKind::Cube: return make_cube(16);
    case MeshKind::Torus: return make_torus(1.1f, 0.45f, 96, 48);
    case MeshKind::SmallSphere: return make_sphere(24, 16);
    case MeshKind::SmallCube: return make_cube(4);
    case MeshKind::SmallerSphere: return make_sphere(16, 12);
    case MeshKind::SmallestSphere: return make_sphere(12, 8);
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
    case MeshKind::SmallerSphere: return "smaller_sphere";
    case MeshKind::SmallestSphere: return "smallest_sphere";
  }
  throw std::logic_error("unknown MeshKind");
}

}  // namespace litstream::render
