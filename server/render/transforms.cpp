// Camera, projection and normal matrices (see transforms.hpp).
#include "render/transforms.hpp"

#include <cmath>

#include <glm/gtc/matrix_transform.hpp>

namespace litstream::render {

glm::mat4 view_matrix(const params::Params::Camera& camera) {
  glm::mat4 view = glm::translate(glm::mat4(1.0f), glm::vec3(0.0f, 0.0f, -float(camera.distance)));
  view = glm::rotate(view, glm::radians(float(camera.elevation)), glm::vec3(1, 0, 0));
  return glm::rotate(view, glm::radians(float(camera.azimuth)), glm::vec3(0, 1, 0));
}

glm::mat4 projection_matrix(double fov_degrees, double aspect) {
  const float beta = 1.0f / std::tan(glm::radians(float(fov_degrees)) * 0.5f);
  const float n = kNearPlane, f = kFarPlane;
  glm::mat4 p(0.0f);  // GLM is column-major: p[column][row]
  p[0][0] = beta / float(aspect);
  p[1][1] = beta;
  p[2][2] = -(f + n) / (f - n);       // alpha
  p[3][2] = -2.0f * f * n / (f - n);  // gamma
  p[2][3] = -1.0f;                    // w = -z
  return p;
}

glm::mat3 normal_matrix(const glm::mat4& model_view) {
  return glm::transpose(glm::inverse(glm::mat3(model_view)));
}

}  // namespace litstream::render
