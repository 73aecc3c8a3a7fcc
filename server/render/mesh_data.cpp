// Generators of the scene's meshes (see mesh_data.hpp).
#include "render/mesh_data.hpp"

#include <cmath>

#include <glm/gtc/constants.hpp>

namespace litstream::render {

namespace {

// Grid of (cols+1) x (rows+1) vertices -> two counter-clockwise triangles per cell, given
// that vertex (i, j) = j * (cols + 1) + i and the caller's orientation makes (i+1) "right"
// and (j+1) "down" as seen from outside.
void grid_indices(MeshData& mesh, std::uint32_t base, int cols, int rows) {
  const auto stride = static_cast<std::uint32_t>(cols + 1);
  for (int j = 0; j < rows; ++j) {
    for (int i = 0; i < cols; ++i) {
      const std::uint32_t a = base + std::uint32_t(j) * stride + std::uint32_t(i);
      const std::uint32_t b = a + 1, c = a + stride, d = c + 1;
      mesh.indices.insert(mesh.indices.end(), {a, c, b, b, c, d});
    }
  }
}

}  // namespace

MeshData make_cube(int n) {
  MeshData mesh;
  // Each face: normal, "right" axis (t_u) and "up" axis so that right x up = normal.
  struct Face {
    glm::vec3 normal, right, up;
  };
  const Face faces[] = {
      {{0, 0, 1}, {1, 0, 0}, {0, 1, 0}},  {{0, 0, -1}, {-1, 0, 0}, {0, 1, 0}},
      {{1, 0, 0}, {0, 0, -1}, {0, 1, 0}}, {{-1, 0, 0}, {0, 0, 1}, {0, 1, 0}},
      {{0, 1, 0}, {1, 0, 0}, {0, 0, -1}}, {{0, -1, 0}, {1, 0, 0}, {0, 0, 1}},
  };
  for (const Face& f : faces) {
    const auto base = static_cast<std::uint32_t>(mesh.vertices.size());
    for (int j = 0; j <= n; ++j) {
      for (int i = 0; i <= n; ++i) {
        const float a = -1.0f + 2.0f * float(i) / float(n);  // along right
        const float b = 1.0f - 2.0f * float(j) / float(n);   // along up, top row first
        // t_v = n x t_u = up, so d/du = d/da and d/dv = d/db (a, b are arc lengths).
        const float w = (1 - a * a) * (1 - b * b);
        const glm::vec3 weight{w, -2 * a * (1 - b * b), -2 * b * (1 - a * a)};
        mesh.vertices.push_back({f.normal + a * f.right + b * f.up,
                                 f.normal,
                                 {float(i) / float(n), float(j) / float(n)},
                                 f.right,
                                 {0.0f, 0.0f},
                                 weight});
      }
    }
    grid_indices(mesh, base, n, n);
  }
  return mesh;
}

MeshData make_sphere(int slices, int stacks) {
  MeshData mesh;
  const float pi = glm::pi<float>();
  for (int j = 0; j <= stacks; ++j) {
    const float theta = pi * float(j) / float(stacks);  // from the north pole down
    for (int i = 0; i <= slices; ++i) {
      const float phi = 2 * pi * float(i) / float(slices);
      // Longitude increases towards +x when seen from +z (outside), so i+1 is "right".
      const glm::vec3 n{std::sin(theta) * std::sin(phi), std::cos(theta),
                        std::sin(theta) * std::cos(phi)};
      const glm::vec3 t_u{std::cos(phi), 0.0f, -std::sin(phi)};
      mesh.vertices.push_back({n,
                               n,
                               {float(i) / float(slices), float(j) / float(stacks)},
                               t_u,
                               {1.0f, 1.0f},
                               {1.0f, 0.0f, 0.0f}});
    }
  }
  grid_indices(mesh, 0, slices, stacks);
  return mesh;
}

MeshData make_torus(float R, float r, int ring_segments, int tube_segments) {
  MeshData mesh;
  const float pi = glm::pi<float>();
  for (int j = 0; j <= tube_segments; ++j) {
    const float psi = 2 * pi * float(j) / float(tube_segments);  // around the tube, from the top
    for (int i = 0; i <= ring_segments; ++i) {
      const float phi = 2 * pi * float(i) / float(ring_segments);  // around the ring
      const glm::vec3 radial{std::sin(phi), 0.0f, std::cos(phi)};
      const glm::vec3 n = std::cos(psi) * glm::vec3(0, 1, 0) + std::sin(psi) * radial;
      const glm::vec3 centre = R * radial;
      const glm::vec3 t_u{std::cos(phi), 0.0f, -std::sin(phi)};
      // Principal curvatures for the outward normal: around the ring sin(psi)/(R + r sin(psi)),
      // around the tube 1/r.
      const float k_u = std::sin(psi) / (R + r * std::sin(psi));
      mesh.vertices.push_back({centre + r * n,
                               n,
                               {float(i) / float(ring_segments), float(j) / float(tube_segments)},
                               t_u,
                               {k_u, 1.0f / r},
                               {1.0f, 0.0f, 0.0f}});
    }
  }
  grid_indices(mesh, 0, ring_segments, tube_segments);
  return mesh;
}

}  // namespace litstream::render
