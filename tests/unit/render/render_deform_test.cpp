// The deformation of lecture sample _01: vertex AND normal move. A deformed sphere rendered
// with per-pixel diffuse light is compared with a CPU reference whose normal comes from
// finite differences of the deformed surface (independent of the shader's analytic
// formula), and is shown to differ clearly from lighting with the undeformed normal.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include <glm/gtc/matrix_transform.hpp>

#include "phong_reference.hpp"
#include "render/renderer.hpp"
#include "render/scene_layout.hpp"
#include "render/transforms.hpp"

namespace litstream::render {
namespace {

constexpr int kSize = 200;
constexpr float kAmplitude = 0.3f;

// The wave of shaders/scene.vert at phase 0, on the unit sphere (weight 1).
float wave(const glm::vec3& q) { return std::sin(4 * q.y) * std::cos(3 * q.x); }
glm::vec3 deformed(const glm::vec3& q) { return q * (1 + kAmplitude * wave(q)); }

struct Hit {
  glm::vec3 q;  // undeformed unit-sphere point (object coordinates)
};

// March the object-space ray to the first point where |x| = 1 + A s(x/|x|), then bisect.
std::optional<Hit> hit_deformed(const glm::vec3& origin, const glm::vec3& dir) {
  auto f = [&](float t) {
    const glm::vec3 x = origin + t * dir;
    const float r = glm::length(x);
    return r - (1 + kAmplitude * wave(x / r));
  };
  // Start where the ray enters the bounding sphere of radius 1 + A.
  const float b = glm::dot(origin, dir),
              c = glm::dot(origin, origin) - (1 + kAmplitude) * (1 + kAmplitude);
  if (b * b - c < 0) return std::nullopt;
  float t0 = -b - std::sqrt(b * b - c), t1 = -b + std::sqrt(b * b - c);
  const float step = 0.002f;
  for (float t = t0; t < t1; t += step) {
    if (f(t + step) < 0) {
      float lo = t, hi = t + step;
      for (int i = 0; i < 40; ++i) {
        const float mid = (lo + hi) / 2;
        (f(mid) < 0 ? hi : lo) = mid;
      }
      return Hit{glm::normalize(origin + hi * dir)};
    }
  }
  return std::nullopt;
}

glm::vec3 finite_difference_normal(const glm::vec3& q) {
  const glm::vec3 helper = std::abs(q.y) < 0.9f ? glm::vec3(0, 1, 0) : glm::vec3(1, 0, 0);
  const glm::vec3 e1 = glm::normalize(glm::cross(helper, q)), e2 = glm::cross(q, e1);
  const float eps = 1e-3f;
  auto at = [&](const glm::vec3& d) { return deformed(glm::normalize(q + d)); };
  const glm::vec3 n =
      glm::normalize(glm::cross(at(eps * e1) - at(-eps * e1), at(eps * e2) - at(-eps * e2)));
  return glm::dot(n, q) > 0 ? n : -n;
}

TEST(Deformation, NormalFollowsTheDeformedSurface) {
  const std::filesystem::path src = LITSTREAM_SOURCE_DIR;
  Renderer renderer({src / "shaders", src / "textures"});
  params::Params p;
  p.model = "sphere";
  p.texture = "white";
  p.shading = "fragment";
  p.animation.deform = kAmplitude;
  p.light.marker = false;
  p.light.position = {3.0, 2.0, -3.0};
  p.light.ambient = {0, 0, 0};
  p.light.diffuse = {1, 1, 1};
  p.light.specular = {0, 0, 0};
  p.camera = {6.0, 45.0, 20.0, 30.0};
  p.stream.width = p.stream.height = kSize;
  p.render.background = {0, 0, 0};
  RgbaFrame frame;
  renderer.render(p, 0.0, frame);  // t = 0: no spin, wave phase 0

  const glm::mat4 mv =
      view_matrix(p.camera) * glm::scale(glm::mat4(1.0f), glm::vec3(kSphereRadius));
  const glm::mat4 eye_to_object = glm::inverse(mv);
  const glm::mat3 n_matrix = normal_matrix(mv);
  const float tan_half = std::tan(glm::radians(float(p.camera.fov)) / 2);
  int compared = 0, max_error = 0;
  double sum_error = 0, sum_error_undeformed = 0;
  for (int y = 0; y < kSize; ++y) {
    for (int x = 0; x < kSize; ++x) {
      const glm::vec3 d_eye{((x + 0.5f) / kSize * 2 - 1) * tan_half,
                            ((y + 0.5f) / kSize * 2 - 1) * tan_half, -1};
      const glm::vec3 origin = glm::vec3(eye_to_object * glm::vec4(0, 0, 0, 1));
      const glm::vec3 dir = glm::normalize(glm::vec3(eye_to_object * glm::vec4(d_eye, 0)));
      const auto hit = hit_deformed(origin, dir);
      if (!hit) continue;
      const glm::vec3 pos_eye = glm::vec3(mv * glm::vec4(deformed(hit->q), 1));
      const glm::vec3 n_eye = glm::normalize(n_matrix * finite_difference_normal(hit->q));
      if (glm::dot(n_eye, -glm::normalize(pos_eye)) < 0.3f) continue;  // grazing: silhouette
      const float want = glm::clamp(test::phong(p, pos_eye, n_eye).r, 0.0f, 1.0f) * 255;
      const float undeformed =
          glm::clamp(test::phong(p, pos_eye, glm::normalize(n_matrix * hit->q)).r, 0.0f, 1.0f) *
          255;
      const int got = frame.pixels[(std::size_t(y) * kSize + x) * 4];
      const int error = std::abs(got - int(std::lround(want)));
      max_error = std::max(max_error, error);
      sum_error += error;
      sum_error_undeformed += std::abs(got - undeformed);
      ++compared;
    }
  }
  ASSERT_GT(compared, 8000);
  const double mean = sum_error / compared, mean_undeformed = sum_error_undeformed / compared;
  std::printf(
      "deformed sphere: %d pixels, max error %d, mean %.2f levels; "
      "against the undeformed normal: mean %.2f levels\n",
      compared, max_error, mean, mean_undeformed);
  // Tolerance: the GPU draws the 96x72 mesh of the deformed surface with interpolated normals,
  // the CPU the exact surface; mean within 1 level, worst pixel within 8 (llvmpipe: 0.37 and 5).
  EXPECT_LE(mean, 1.0);
  EXPECT_LE(max_error, 8);
  // The undeformed normal would be far off: the test can tell the two apart.
  EXPECT_GT(mean_undeformed, 8 * std::max(mean, 0.5));
}

}  // namespace
}  // namespace litstream::render
