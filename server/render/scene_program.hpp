// The scene and marker GL programs (shaders/scene.*, shaders/marker.*) with their uniform
// locations looked up once, and setters that take the parameters. The scene shaders are
// compiled four times (vertex/fragment shading x phong/blinn, via #defines), because a
// software rasteriser runs both sides of a uniform branch.
#pragma once

#include <array>
#include <filesystem>
#include <string>
#include <vector>

#include <glm/glm.hpp>

#include "params/params.hpp"
#include "render/gl_handles.hpp"

namespace litstream::render {

class SceneProgram {
 public:
  explicit SceneProgram(const std::filesystem::path& shader_dir);

  // Binds the program and sets everything that is the same for all objects of a frame.
  void use_for_frame(const params::Params& params, const glm::mat4& projection, float phase);
  void set_object(const glm::mat4& model_view) const;

 private:
  struct Variant {
    Variant(const std::filesystem::path& dir, const std::vector<std::string>& defines);
    GlProgram program;
    GLint mv, p, n, deform, phase, light_position, la, ld, ls, ka, kd, ks, shininess, sampler;
  };
  std::array<Variant, 4> variants_;  // index: per_fragment * 2 + blinn
  const Variant* current_ = nullptr;
};

class MarkerProgram {
 public:
  explicit MarkerProgram(const std::filesystem::path& shader_dir);
  void use(const glm::mat4& model_view, const glm::mat4& projection, const glm::vec3& colour) const;

 private:
  GlProgram program_;
  GLint mv_, p_, colour_;
};

}  // namespace litstream::render
