// The generated meshes: unit normals pointing outwards, counter-clockwise triangles seen
// from outside, a tangent frame orthogonal to the normal, the cube's wave weight zero at edges.
#include <gtest/gtest.h>

#include "render/mesh_data.hpp"

namespace litstream::render {
namespace {

void check_mesh(const MeshData& mesh, const char* name) {
  ASSERT_FALSE(mesh.indices.empty()) << name;
  ASSERT_EQ(mesh.indices.size() % 3, 0u) << name;
  for (const Vertex& v : mesh.vertices) {
    ASSERT_NEAR(glm::length(v.normal), 1.0f, 1e-5f) << name;
    ASSERT_NEAR(glm::length(v.tangent), 1.0f, 1e-5f) << name;
    ASSERT_NEAR(glm::dot(v.normal, v.tangent), 0.0f, 1e-5f) << name;
  }
  int degenerate = 0;
  for (std::size_t i = 0; i < mesh.indices.size(); i += 3) {
    const Vertex& a = mesh.vertices[mesh.indices[i]];
    const Vertex& b = mesh.vertices[mesh.indices[i + 1]];
    const Vertex& c = mesh.vertices[mesh.indices[i + 2]];
    const glm::vec3 face = glm::cross(b.position - a.position, c.position - a.position);
    if (glm::length(face) < 1e-6f) {
      ++degenerate;  // a sphere's pole rows
      continue;
    }
    ASSERT_GT(glm::dot(face, a.normal + b.normal + c.normal), 0.0f)
        << name << ": triangle " << i / 3 << " is clockwise seen from outside";
  }
  EXPECT_LT(degenerate, int(mesh.indices.size() / 3 / 10)) << name;
}

TEST(MeshData, SphereIsAUnitSphereWithOutwardNormals) {
  const MeshData sphere = make_sphere(32, 16);
  check_mesh(sphere, "sphere");
  for (const Vertex& v : sphere.vertices) {
    ASSERT_NEAR(glm::length(v.position), 1.0f, 1e-5f);
    ASSERT_NEAR(glm::dot(v.position, v.normal), 1.0f, 1e-5f);
  }
}

TEST(MeshData, CubeAndTorus) {
  check_mesh(make_cube(4), "cube");
  check_mesh(make_torus(1.0f, 0.4f, 32, 16), "torus");
}

TEST(MeshData, CubeWaveWeightVanishesAtTheEdges) {
  const MeshData cube = make_cube(4);
  for (const Vertex& v : cube.vertices) {
    const glm::vec3 p = glm::abs(v.position);
    const int on_edges = (p.x > 0.999f) + (p.y > 0.999f) + (p.z > 0.999f);
    if (on_edges >= 2) {
      ASSERT_NEAR(v.weight.x, 0.0f, 1e-6f);
    }
  }
}

}  // namespace
}  // namespace litstream::render
