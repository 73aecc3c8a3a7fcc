// A mesh uploaded once to GL: vertex array, vertex and index buffers; draw() issues one call.
#pragma once

#include "render/gl_handles.hpp"
#include "render/mesh_data.hpp"

namespace litstream::render {

// Attribute locations shared with shaders/scene.vert and shaders/marker.vert.
enum AttributeLocation : GLuint {
  kPositionAttrib = 0,
  kNormalAttrib = 1,
  kUvAttrib = 2,
  kTangentAttrib = 3,
  kCurvatureAttrib = 4,
  kWeightAttrib = 5,
};

class GpuMesh {
 public:
  explicit GpuMesh(const MeshData& data);
  void draw() const;

 private:
  GlVertexArray vao_;
  GlBuffer vertices_;
  GlBuffer indices_;
  GLsizei index_count_ = 0;
};

}  // namespace litstream::render
