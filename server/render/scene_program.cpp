// Program loading and uniform upload (see scene_program.hpp).
#include "render/scene_program.hpp"

#include <glm/gtc/type_ptr.hpp>

#include "render/shader_program.hpp"
#include "render/transforms.hpp"

namespace litstream::render {

namespace {

glm::vec3 vec(const params::Vec3& v) { return {float(v[0]), float(v[1]), float(v[2])}; }
void set3(GLint location, const params::Vec3& v) { glUniform3fv(location, 1, glm::value_ptr(vec(v))); }

}  // namespace

SceneProgram::Variant::Variant(const std::filesystem::path& dir,
                               const std::vector<std::string>& defines)
    : program(load_program(dir / "scene.vert", dir / "scene.frag", defines)) {
  const GLuint id = program.get();
  mv = uniform_location(id, "uMVMatrix");
  p = uniform_location(id, "uPMatrix");
  n = uniform_location(id, "uNMatrix");
  deform = uniform_location(id, "uDeform");
  phase = uniform_location(id, "uPhase");
  light_position = uniform_location(id, "uLightPosition");
  la = uniform_location(id, "uAmbientLightColor");
  ld = uniform_location(id, "uDiffuseLightColor");
  ls = uniform_location(id, "uSpecularLightColor");
  ka = uniform_location(id, "uAmbientReflection");
  kd = uniform_location(id, "uDiffuseReflection");
  ks = uniform_location(id, "uSpecularReflection");
  shininess = uniform_location(id, "uShininess");
  sampler = uniform_location(id, "uSampler");
}

SceneProgram::SceneProgram(const std::filesystem::path& dir)
    : variants_{Variant(dir, {}), Variant(dir, {"BLINN"}), Variant(dir, {"PER_FRAGMENT"}),
                Variant(dir, {"PER_FRAGMENT", "BLINN"})} {}

void SceneProgram::use_for_frame(const params::Params& params, const glm::mat4& projection,
                                 float phase) {
  const bool per_fragment = params.shading == "fragment";
  const bool blinn = params.material.specular_model == "blinn";
  const Variant& v = variants_[std::size_t(per_fragment) * 2 + std::size_t(blinn)];
  current_ = &v;
  glUseProgram(v.program.get());
  glUniformMatrix4fv(v.p, 1, GL_FALSE, glm::value_ptr(projection));
  glUniform1f(v.deform, float(params.animation.deform));
  glUniform1f(v.phase, phase);
  set3(v.light_position, params.light.position);
  set3(v.la, params.light.ambient);
  set3(v.ld, params.light.diffuse);
  set3(v.ls, params.light.specular);
  set3(v.ka, params.material.ambient);
  set3(v.kd, params.material.diffuse);
  set3(v.ks, params.material.specular);
  glUniform1f(v.shininess, float(params.material.shininess));
  glUniform1i(v.sampler, 0);
}

void SceneProgram::set_object(const glm::mat4& model_view) const {
  glUniformMatrix4fv(current_->mv, 1, GL_FALSE, glm::value_ptr(model_view));
  glUniformMatrix3fv(current_->n, 1, GL_FALSE, glm::value_ptr(normal_matrix(model_view)));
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
