// The scene and marker GL programs (shaders/scene.*, shaders/marker.*, with lighting.glsl
// spliced into the scene's) and their uniforms. The scene shaders are compiled four times
// (vertex/fragment shading x phong/blinn, via #defines), because a software rasteriser runs
// both sides of a uniform branch. Uniforms that parameters feed come from the parameter table.
#pragma once

#include <array>
#include <filesystem>
#include <string>
#include <vector>

#include <glm/glm.hpp>

#include "params/param_table.hpp"
#include "render/gl_handles.hpp"

namespace litstream::render {

class SceneProgram {
 public:
  // Throws when a shader does not build, or when a uniform the table names is used by no
  // variant at all (a misspelt name); one variant may leave out what it does not need.
  SceneProgram(const std::filesystem::path& shader_dir, const params::ParamTable& table);

  // Binds the program and sets everything that is the same for all objects of a frame.
  void use_for_frame(const params::Params& params, const glm::mat4& projection, float phase);
  void set_object(const glm::mat4& model_view) const;

 private:
  // A uniform that a parameter feeds, with its location in each variant (-1: not used there).
  struct ParamUniform {
    const params::ParamDef* def;
    std::array<GLint, 4> location;
  };
  struct Variant {
    Variant(const std::filesystem::path& dir, std::vector<std::string> defines);
    GlProgram program;
    GLint mv, p, n, phase, sampler;  // set by the renderer itself, in every variant
  };
  std::array<Variant, 4> variants_;  // index: per_fragment * 2 + blinn
  std::vector<ParamUniform> param_uniforms_;
  std::size_t current_ = 0;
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
