// Object placement and rotation over time (see scene_layout.hpp).
#include "render/scene_layout.hpp"

#include <cmath>

#include <glm/gtc/constants.hpp>
#include <glm/gtc/matrix_transform.hpp>

namespace litstream::render {

namespace {

// A rising spiral (after webgl_spiral_kobe): objects climb a helix round a central sphere
// and shrink away at its ends to re-enter at the bottom, while each spins; cubes and spheres
// alternate and the whole helix turns slowly.
void spiral(float phase, std::vector<DrawItem>& out) {
  const glm::mat4 turn = glm::rotate(glm::mat4(1.0f), 0.25f * phase, glm::vec3(0, 1, 0));
  out.push_back({MeshKind::MediumSphere,
                 glm::scale(glm::rotate(turn, 0.5f * phase, glm::vec3(0, 1, 0)), glm::vec3(0.7f))});
  const float turns = 2.5f;
  for (int i = 0; i < kSpiralObjects; ++i) {
    float s = float(i) / float(kSpiralObjects) + 0.02f * phase;  // 0 bottom .. 1 top
    s -= std::floor(s);
    const float angle = 2.0f * glm::pi<float>() * turns * s;
    const glm::vec3 where{1.6f * std::sin(angle), -1.7f + 3.4f * s, 1.6f * std::cos(angle)};
    const float fade = glm::smoothstep(0.0f, 0.06f, s) * (1.0f - glm::smoothstep(0.94f, 1.0f, s));
    glm::mat4 m = glm::translate(turn, where);
    m = glm::rotate(m, 1.3f * phase + 0.7f * float(i), glm::normalize(glm::vec3(0.4f, 1.0f, 0.2f)));
    m = glm::scale(m, glm::vec3(0.21f * fade));
    out.push_back({i % 2 == 0 ? MeshKind::SmallCube : MeshKind::SmallSphere, m});
  }
}

}  // namespace

void layout_scene(const params::Params& params, double t, std::vector<DrawItem>& out) {
  out.clear();
  const float phase = float(params.animation.speed * t);
  const glm::mat4 spin = glm::rotate(glm::mat4(1.0f), 0.5f * phase, glm::vec3(0, 1, 0));
  if (params.model == "spiral") {
    spiral(phase, out);
  } else if (params.model == "cube") {
    const glm::mat4 tilt = glm::rotate(glm::mat4(1.0f), 0.4f, glm::vec3(1, 0, 0.3f));
    out.push_back({MeshKind::Cube, glm::scale(tilt * spin, glm::vec3(0.9f))});
  } else if (params.model == "torus") {
    const glm::mat4 tilt = glm::rotate(glm::mat4(1.0f), 0.6f, glm::vec3(1, 0, 0));
    out.push_back({MeshKind::Torus, tilt * spin});
  } else {
    out.push_back({MeshKind::Sphere, glm::scale(spin, glm::vec3(kSphereRadius))});
  }
}

}  // namespace litstream::render
