// CPU Phong and ray-sphere intersection (see phong_reference.hpp).
#include "phong_reference.hpp"

#include <cmath>

namespace litstream::render::test {

namespace {
glm::vec3 v3(const params::Vec3& v) { return {float(v[0]), float(v[1]), float(v[2])}; }
}  // namespace

glm::vec3 phong(const params::Params& p, const glm::vec3& position_eye, const glm::vec3& n) {
  const glm::vec3 l = glm::normalize(v3(p.light.position) - position_eye);
  const glm::vec3 v = -glm::normalize(position_eye);
  const float diffuse = std::max(glm::dot(n, l), 0.0f);
  float specular = 0;
  if (p.material.specular_model == "blinn") {
    specular =
        std::pow(std::max(glm::dot(n, glm::normalize(l + v)), 0.0f), float(p.material.shininess));
  } else {
    const glm::vec3 r = glm::reflect(-l, n);
    specular = std::pow(std::max(glm::dot(r, v), 0.0f), float(p.material.shininess));
  }
  return v3(p.light.ambient) * v3(p.material.ambient) +
         v3(p.light.diffuse) * v3(p.material.diffuse) * diffuse +
         v3(p.light.specular) * v3(p.material.specular) * specular;
}

std::optional<SurfaceHit> hit_sphere(const params::Params& p, int x, int y, const glm::vec3& centre,
                                     float radius) {
  const float w = float(p.stream.width), h = float(p.stream.height);
  const float tan_half = std::tan(glm::radians(float(p.camera.fov)) / 2);
  const float ndc_x = (float(x) + 0.5f) / w * 2 - 1, ndc_y = (float(y) + 0.5f) / h * 2 - 1;
  const glm::vec3 d = glm::normalize(glm::vec3(ndc_x * tan_half * w / h, ndc_y * tan_half, -1));
  // |t d - c|^2 = r^2
  const float b = glm::dot(d, centre);
  const float disc = b * b - glm::dot(centre, centre) + radius * radius;
  if (disc < 0) return std::nullopt;
  const glm::vec3 position = (b - std::sqrt(disc)) * d;
  return SurfaceHit{position, (position - centre) / radius};
}

}  // namespace litstream::render::test
