// Mesh → bufferViews and accessors (see gltf_mesh.hpp).
#include "render/gltf_mesh.hpp"

#include <cstddef>
#include <limits>

namespace litstream::render {

namespace {

// The vertex is copied as it is: 16 floats, no padding, so the stride is its size.
static_assert(sizeof(Vertex) == 16 * sizeof(float));
static_assert(offsetof(Vertex, weight) == 13 * sizeof(float));

// POSITION needs min and max (the specification requires them).
nlohmann::json position_bounds(const MeshData& mesh) {
  glm::vec3 lo(std::numeric_limits<float>::max()), hi(std::numeric_limits<float>::lowest());
  for (const Vertex& v : mesh.vertices) {
    lo = glm::min(lo, v.position);
    hi = glm::max(hi, v.position);
  }
  return {{"min", {lo.x, lo.y, lo.z}}, {"max", {hi.x, hi.y, hi.z}}};
}

template <typename T>
std::span<const std::uint8_t> bytes_of(const std::vector<T>& v) {
  return {reinterpret_cast<const std::uint8_t*>(v.data()), v.size() * sizeof(T)};
}

}  // namespace

int add_gltf_mesh(GlbWriter& glb, const MeshData& mesh, std::string_view name, int material) {
  const int vertices =
      glb.add_buffer_view(bytes_of(mesh.vertices), gltf::kArrayBuffer, sizeof(Vertex));
  const std::size_t n = mesh.vertices.size();
  auto attribute = [&](std::size_t offset, const char* type,
                       nlohmann::json extra = nlohmann::json::object()) {
    return glb.add_accessor(vertices, offset, gltf::kFloat, n, type, std::move(extra));
  };
  const nlohmann::json attributes = {
      {"POSITION", attribute(offsetof(Vertex, position), "VEC3", position_bounds(mesh))},
      {"NORMAL", attribute(offsetof(Vertex, normal), "VEC3")},
      {"TEXCOORD_0", attribute(offsetof(Vertex, uv), "VEC2")},
      {kTangentAttribute, attribute(offsetof(Vertex, tangent), "VEC3")},
      {kCurvatureAttribute, attribute(offsetof(Vertex, curvature), "VEC2")},
      {kWeightAttribute, attribute(offsetof(Vertex, weight), "VEC3")}};
  const int index_view = glb.add_buffer_view(bytes_of(mesh.indices), gltf::kElementArrayBuffer);
  const int indices =
      glb.add_accessor(index_view, 0, gltf::kUnsignedInt, mesh.indices.size(), "SCALAR");
  return glb.add("meshes", {{"name", name},
                            {"primitives",
                             {{{"attributes", attributes},
                               {"indices", indices},
                               {"material", material},
                               {"mode", 4}}}}});
}

}  // namespace litstream::render
