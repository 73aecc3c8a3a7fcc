// What the scene draws at animation time t: one model matrix per object (the chosen model, or
// the spiral of small textured objects after the lecture's webgl_spiral_kobe). No GL.
#pragma once

#include <cstddef>
#include <vector>

#include <glm/glm.hpp>

#include "params/params.hpp"

namespace litstream::render {

// The numbers are those of the frame state's mesh byte: new meshes go at the end.
// SmallerSphere and SmallestSphere are coarser levels of detail (draw_culling.hpp).
enum class MeshKind {
  Sphere,
  MediumSphere,
  Cube,
  Torus,
  SmallSphere,
  SmallCube,
  SmallerSphere,
  SmallestSphere
};
inline constexpr std::size_t kMeshKinds = std::size_t(MeshKind::SmallestSphere) + 1;

struct DrawItem {
  MeshKind mesh;
  glm::mat4 model;
};

inline constexpr int kSpiralObjects = 30;
inline constexpr float kSphereRadius = 1.5f;  // model "sphere": centred at the origin

// Fills `out` (cleared, capacity kept) with the objects of params.model at time t.
// The animation phase is animation.speed * t; `playing` is the caller's clock, not used here.
void layout_scene(const params::Params& params, double t, std::vector<DrawItem>& out);

}  // namespace litstream::render
