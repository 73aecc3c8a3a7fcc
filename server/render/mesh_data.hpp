// CPU-side meshes (cube, UV sphere, torus) with per-vertex normals, UVs and the surface
// frame the vertex shader needs to deform a surface and recompute its normal analytically.
#pragma once

#include <cstdint>
#include <vector>

#include <glm/glm.hpp>

namespace litstream::render {

// The deformation (shaders/scene.vert) moves a vertex along its normal by
// h = amplitude * weight * wave(p) and recomputes the normal from the deformed tangents
// dp'/du = (1 + h*k_u) t_u + dh/du n and dp'/dv = (1 + h*k_v) t_v + dh/dv n, with t_v = n x t_u,
// so each vertex carries its principal tangent t_u, the principal curvatures (k_u, k_v) and a
// weight with its derivatives (w, dw/du, dw/dv) along t_u and t_v (arc length). The weight
// fades the wave to zero at a cube's edges so its faces do not tear apart.
struct Vertex {
  glm::vec3 position;
  glm::vec3 normal;
  glm::vec2 uv;  // v = 0 at the top of the image
  glm::vec3 tangent;
  glm::vec2 curvature;
  glm::vec3 weight;
};

struct MeshData {
  std::vector<Vertex> vertices;
  std::vector<std::uint32_t> indices;  // triangles, counter-clockwise seen from outside
};

MeshData make_cube(int subdivisions);          // side 2, centred, per-face normals
MeshData make_sphere(int slices, int stacks);  // radius 1
MeshData make_torus(float ring_radius, float tube_radius, int ring_segments, int tube_segments);

}  // namespace litstream::render
