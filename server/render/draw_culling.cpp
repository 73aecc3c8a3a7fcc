// Level of detail and culling by what an object covers on screen (see draw_culling.hpp).
#include "render/draw_culling.hpp"

#include <algorithm>
#include <array>
#include <cmath>

#include <glm/gtc/constants.hpp>

#include "render/scene_meshes.hpp"
#include "render/transforms.hpp"

namespace litstream::render {

namespace {

// The small sphere's coarser levels, finest first. The big and medium spheres keep their
// meshes at every size: their per-vertex highlights are the lecture's picture, and a
// stream's size must not change how they look.
constexpr std::array kSphereChain = {MeshKind::SmallSphere, MeshKind::SmallerSphere,
                                     MeshKind::SmallestSphere};

float uniform_scale(const glm::mat4& model_view) { return glm::length(glm::vec3(model_view[0])); }

// The object's bounding sphere in eye coordinates: centre and radius.
struct EyeBound {
  glm::vec3 centre;
  float radius;
};

// `deform`: the wave moves a vertex by at most |deform| along its normal (weight, wave <= 1).
EyeBound eye_bound(MeshKind mesh, const glm::mat4& model_view, float deform) {
  const float r = mesh_bounding_radius(mesh) + std::abs(deform);
  return {glm::vec3(model_view[3]), r * uniform_scale(model_view)};
}

// Radius in pixels on screen, or +inf when the object reaches the near plane.
float projected_radius(const EyeBound& b, const CullView& view) {
  const float depth = -b.centre.z;
  if (depth - b.radius <= kNearPlane) return INFINITY;
  return b.radius * view.projection[1][1] * 0.5f * float(view.height) / depth;
}

// Whether a sphere at (along, z) of radius r lies beyond one of the two side planes through
// the eye where along * p = -z or -along * p = -z (p: the projection's scale on that axis).
bool beyond_side_planes(float along, float p, float z, float r) {
  return (p * std::abs(along) + z) / std::sqrt(p * p + 1.0f) > r;
}

}  // namespace

float mesh_bounding_radius(MeshKind mesh) {
  static const auto radii = [] {
    std::array<float, kMeshKinds> r{};
    for (std::size_t k = 0; k < kMeshKinds; ++k)
      for (const Vertex& v : mesh_data(MeshKind(k)).vertices)
        r[k] = std::max(r[k], glm::length(v.position));
    return r;
  }();
  return radii[std::size_t(mesh)];
}

MeshKind level_of_detail(MeshKind mesh, const glm::mat4& model_view, const CullView& view) {
  const auto finest = std::find(kSphereChain.begin(), kSphereChain.end(), mesh);
  if (finest == kSphereChain.end()) return mesh;
  // The undeformed size: the wave's bulges do not need finer facets than the sphere.
  const float radius = projected_radius(eye_bound(mesh, model_view, 0.0f), view);
  const float slices_needed = 2.0f * glm::pi<float>() * radius / kMaxFacetPixels;
  MeshKind chosen = *finest;
  for (auto it = finest; it != kSphereChain.end() && float(sphere_slices(*it)) >= slices_needed;
       ++it)
    chosen = *it;
  return chosen;
}

bool culled(MeshKind mesh, const glm::mat4& model_view, const CullView& view) {
  const EyeBound b = eye_bound(mesh, model_view, view.deform);
  if (projected_radius(b, view) < 0.5f) return true;
  const glm::vec3 c = b.centre;
  if (c.z - b.radius > -kNearPlane || -c.z - b.radius > kFarPlane) return true;
  return beyond_side_planes(c.x, view.projection[0][0], c.z, b.radius) ||
         beyond_side_planes(c.y, view.projection[1][1], c.z, b.radius);
}

}  // namespace litstream::render
