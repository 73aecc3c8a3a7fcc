// Program loading and uniform upload (see scene_program.hpp).
#include "render/scene_program.hpp"

#include <stdexcept>

#include <glm/gtc/type_ptr.hpp>

#include "render/shader_program.hpp"
#include "render/transforms.hpp"

namespace litstream::render {

namespace {

// Uploads one parameter's value to `location` of the bound program, by the parameter's kind.
// `p` is a copy: the table's accessors return references into a Params they may write.
void set_param_uniform(const params::ParamDef& def, GLint location, params::Params& p) {
  if (location < 0) return;
  switch (def.kind) {
    case params::Kind::Number:
      glUniform1f(location, float(std::get<params::ParamDef::NumberRef>(def.ref)(p)));
      return;
    case params::Kind::Integer:
      glUniform1i(location, std::get<params::ParamDef::IntegerRef>(def.ref)(p));
      return;
    case params::Kind::Boolean:
      glUniform1i(location, std::get<params::ParamDef::BooleanRef>(def.ref)(p) ? 1 : 0);
      return;
    case params::Kind::Vec3:
    case params::Kind::Color: {
      const auto& v = std::get<params::ParamDef::Vec3Ref>(def.ref)(p);
      glUniform3f(location, float(v[0]), float(v[1]), float(v[2]));
      return;
    }
    case params::Kind::Choice: return;  // choices pick variants (#defines), never uniforms
  }
}

}  // namespace

SceneProgram::Variant::Variant(const std::filesystem::path& dir, std::vector<std::string> defines)
    : program(load_program(dir / "scene.vert", dir / "scene.frag",
                           ShaderSplice{std::move(defines), {dir / "lighting.glsl"}})) {
  const GLuint id = program.get();
  mv = uniform_location(id, "uMVMatrix");
  p = uniform_location(id, "uPMatrix");
  n = uniform_location(id, "uNMatrix");
  phase = uniform_location(id, "uPhase");
  sampler = uniform_location(id, "uSampler");
}

SceneProgram::SceneProgram(const std::filesystem::path& dir, const params::ParamTable& table)
    : variants_{Variant(dir, {}), Variant(dir, {"BLINN"}), Variant(dir, {"PER_FRAGMENT"}),
                Variant(dir, {"PER_FRAGMENT", "BLINN"})} {
  for (const auto& def : table.defs()) {
    if (def.uniform.empty()) continue;
    if (def.kind == params::Kind::Choice)
      throw std::logic_error(def.path +
                             ": a choice picks a shader variant, it cannot feed a uniform");
    ParamUniform u{&def, {}};
    bool used = false;
    for (std::size_t i = 0; i < variants_.size(); ++i) {
      u.location[i] = glGetUniformLocation(variants_[i].program.get(), def.uniform.c_str());
      used = used || u.location[i] >= 0;
    }
    if (!used)
      throw std::runtime_error("no scene shader variant uses uniform '" + def.uniform +
                               "', which parameter " + def.path + " feeds");
    param_uniforms_.push_back(u);
  }
}

void SceneProgram::use_for_frame(const params::Params& params, const glm::mat4& projection,
                                 float phase) {
  const bool per_fragment = params.shading == "fragment";
  const bool blinn = params.material.specular_model == "blinn";
  current_ = std::size_t(per_fragment) * 2 + std::size_t(blinn);
  const Variant& v = variants_[current_];
  glUseProgram(v.program.get());
  glUniformMatrix4fv(v.p, 1, GL_FALSE, glm::value_ptr(projection));
  glUniform1f(v.phase, phase);
  glUniform1i(v.sampler, 0);
  params::Params values = params;
  for (const auto& u : param_uniforms_) set_param_uniform(*u.def, u.location[current_], values);
}

void SceneProgram::set_object(const glm::mat4& model_view) const {
  const Variant& v = variants_[current_];
  glUniformMatrix4fv(v.mv, 1, GL_FALSE, glm::value_ptr(model_view));
  glUniformMatrix3fv(v.n, 1, GL_FALSE, glm::value_ptr(normal_matrix(model_view)));
}

MarkerProgram::MarkerProgram(const std::filesystem::path& dir)
    : program_(load_program(dir / "marker.vert", dir / "marker.frag")) {
  mv_ = uniform_location(program_.get(), "uMVMatrix");
  p_ = uniform_location(program_.get(), "uPMatrix");
  colour_ = uniform_location(program_.get(), "uColor");
}

void MarkerProgram::use(const glm::mat4& model_view, const glm::mat4& projection,
                        const glm::vec3& colour) const {
  glUseProgram(program_.get());
  glUniformMatrix4fv(mv_, 1, GL_FALSE, glm::value_ptr(model_view));
  glUniformMatrix4fv(p_, 1, GL_FALSE, glm::value_ptr(projection));
  glUniform3fv(colour_, 1, glm::value_ptr(colour));
}

}  // namespace litstream::render
