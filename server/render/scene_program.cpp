// Program loading and uniform upload (see scene_program.hpp).
#include "render/scene_program.hpp"

#include <stdexcept>
#include <utility>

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

SceneSources SceneSources::from_dir(const std::filesystem::path& dir) {
  const auto file = [&](const char* name) {
    const auto path = dir / name;
    return ShaderText{path.string(), read_shader_file(path)};
  };
  return {file("scene.vert"), file("scene.frag"), file("lighting.glsl"), file("deform.glsl")};
}

std::size_t variant_of(const params::Params& params) {
  const bool per_fragment = params.shading == "fragment";
  const bool blinn = params.material.specular_model == "blinn";
  return std::size_t(per_fragment) * 2 + std::size_t(blinn);
}

SceneProgram::Variant::Variant(const SceneSources& s, std::size_t index, bool strict)
    : program(link_program(s.vertex, {variant_defines(index), {s.lighting, s.deform}}, s.fragment,
                           {variant_defines(index), {s.lighting}})) {
  const GLuint id = program.get();
  const auto location = [&](const char* name) {
    return strict ? uniform_location(id, name) : glGetUniformLocation(id, name);
  };
  mv = location("uMVMatrix");
  p = location("uPMatrix");
  n = location("uNMatrix");
  phase = location("uPhase");
  sampler = location("uSampler");
}

SceneProgram::SceneProgram(SceneSources sources, const params::ParamTable& table, bool strict)
    : sources_(std::move(sources)), strict_(strict) {
  for (const auto& def : table.defs()) {
    if (def.uniform.empty()) continue;
    if (def.kind == params::Kind::Choice)
      throw std::logic_error(def.path +
                             ": a choice picks a shader variant, it cannot feed a uniform");
    param_defs_.push_back(&def);
  }
  if (!strict_) return;
  for (std::size_t i = 0; i < kSceneVariants; ++i) prepare(i);
  for (std::size_t k = 0; k < param_defs_.size(); ++k) {
    bool used = false;
    for (const auto& v : variants_) used = used || v->param_locations[k] >= 0;
    if (!used)
      throw std::runtime_error("no scene shader variant uses uniform '" + param_defs_[k]->uniform +
                               "', which parameter " + param_defs_[k]->path + " feeds");
  }
}

void SceneProgram::prepare(std::size_t index) { variant(index); }

SceneProgram::Variant& SceneProgram::variant(std::size_t index) {
  if (failures_[index]) std::rethrow_exception(failures_[index]);
  if (variants_[index]) return *variants_[index];
  try {
    Variant& v = variants_[index].emplace(sources_, index, strict_);
    for (const auto* def : param_defs_)
      v.param_locations.push_back(glGetUniformLocation(v.program.get(), def->uniform.c_str()));
    return v;
  } catch (...) {
    variants_[index].reset();
    failures_[index] = std::current_exception();
    throw;
  }
}

void SceneProgram::use_for_frame(const params::Params& params, const glm::mat4& projection,
                                 float phase) {
  const std::size_t index = variant_of(params);
  const Variant& v = variant(index);
  current_ = index;
  glUseProgram(v.program.get());
  glUniformMatrix4fv(v.p, 1, GL_FALSE, glm::value_ptr(projection));
  glUniform1f(v.phase, phase);
  glUniform1i(v.sampler, 0);
  params::Params values = params;
  for (std::size_t k = 0; k < param_defs_.size(); ++k)
    set_param_uniform(*param_defs_[k], v.param_locations[k], values);
}

void SceneProgram::set_object(const glm::mat4& model_view) const {
  const Variant& v = *variants_[current_];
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
