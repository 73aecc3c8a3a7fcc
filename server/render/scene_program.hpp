// The scene and marker GL programs (shaders/scene.*, shaders/marker.*, with lighting.glsl
// spliced into both scene shaders and deform.glsl into the vertex one, or a room's own texts
// of those two) and their uniforms. The scene shaders are compiled four times
// (vertex/fragment shading x phong/blinn, via #defines), because a software rasteriser runs
// both sides of a uniform branch. Uniforms that parameters feed come from the parameter table.
#pragma once

#include <array>
#include <exception>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <glm/glm.hpp>

#include "params/param_table.hpp"
#include "render/gl_handles.hpp"
#include "render/shader_program.hpp"

namespace litstream::render {

// The texts of the scene program: scene.vert and scene.frag, and what is spliced into them.
struct SceneSources {
  ShaderText vertex, fragment;
  ShaderText lighting;  // into both shaders: lightWeighting()
  ShaderText deform;    // into the vertex shader, after lighting: deform()
  // The lecture's: shaders/scene.vert, scene.frag, lighting.glsl, deform.glsl (throws when
  // one cannot be read).
  static SceneSources from_dir(const std::filesystem::path& shader_dir);
};

// The variants (shader/scene_shader.hpp), and the one a frame of `params` draws with.
using shader::kSceneVariants;
using shader::variant_defines;
std::size_t variant_of(const params::Params& params);

class SceneProgram {
 public:
  // The lecture's program (`strict`): every variant is built now, and this throws when a
  // shader does not build or when a uniform the table names is used by no variant at all (a
  // misspelt name); one variant may leave out what it does not need. A room's own program
  // (not strict) builds each variant when it is first needed, and may leave out any uniform.
  SceneProgram(SceneSources sources, const params::ParamTable& table, bool strict);

  // Builds `variant` now unless it is built: throws ShaderCompileError or std::runtime_error
  // (a link error), and then throws the same again each time, without compiling it again.
  void prepare(std::size_t variant);
  // Binds the program and sets everything that is the same for all objects of a frame
  // (prepares the variant first).
  void use_for_frame(const params::Params& params, const glm::mat4& projection, float phase);
  void set_object(const glm::mat4& model_view) const;

 private:
  struct Variant {
    Variant(const SceneSources& sources, std::size_t index, bool strict);
    GlProgram program;
    GLint mv, p, n, phase, sampler;      // set by the renderer itself (-1: a room's leaves it out)
    std::vector<GLint> param_locations;  // of param_defs_, in order (-1: not used there)
  };
  Variant& variant(std::size_t index);

  const SceneSources sources_;
  const bool strict_;
  std::vector<const params::ParamDef*> param_defs_;  // the parameters that feed uniforms
  std::array<std::optional<Variant>, kSceneVariants> variants_;
  std::array<std::exception_ptr, kSceneVariants> failures_;  // why a variant does not build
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
