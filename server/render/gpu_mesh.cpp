// Mesh upload and drawing (see gpu_mesh.hpp).
#include "render/gpu_mesh.hpp"

#include <cstddef>

namespace litstream::render {

GpuMesh::GpuMesh(const MeshData& data)
    : vao_(make_vertex_array()), vertices_(make_buffer()), indices_(make_buffer()),
      index_count_(static_cast<GLsizei>(data.indices.size())) {
  glBindVertexArray(vao_.get());
  glBindBuffer(GL_ARRAY_BUFFER, vertices_.get());
  glBufferData(GL_ARRAY_BUFFER, GLsizeiptr(data.vertices.size() * sizeof(Vertex)),
               data.vertices.data(), GL_STATIC_DRAW);
  glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, indices_.get());
  glBufferData(GL_ELEMENT_ARRAY_BUFFER, GLsizeiptr(data.indices.size() * sizeof(std::uint32_t)),
               data.indices.data(), GL_STATIC_DRAW);
  auto attrib = [](GLuint location, GLint size, std::size_t offset) {
    glEnableVertexAttribArray(location);
    glVertexAttribPointer(location, size, GL_FLOAT, GL_FALSE, sizeof(Vertex),
                          reinterpret_cast<const void*>(offset));
  };
  attrib(kPositionAttrib, 3, offsetof(Vertex, position));
  attrib(kNormalAttrib, 3, offsetof(Vertex, normal));
  attrib(kUvAttrib, 2, offsetof(Vertex, uv));
  attrib(kTangentAttrib, 3, offsetof(Vertex, tangent));
  attrib(kCurvatureAttrib, 2, offsetof(Vertex, curvature));
  attrib(kWeightAttrib, 3, offsetof(Vertex, weight));
  glBindVertexArray(0);
}

void GpuMesh::draw() const {
  glBindVertexArray(vao_.get());
  glDrawElements(GL_TRIANGLES, index_count_, GL_UNSIGNED_INT, nullptr);
}

}  // namespace litstream::render
