// The lecture's matrices: normal matrix (N^T M = I, N = M for rotations), the perspective
// projection of known points, and the camera placement.
#include <gtest/gtest.h>

#include <glm/gtc/matrix_transform.hpp>

#include "render/transforms.hpp"

namespace litstream::render {
namespace {

void expect_near(const glm::mat3& a, const glm::mat3& b, float tolerance) {
  for (int c = 0; c < 3; ++c)
    for (int r = 0; r < 3; ++r)
      EXPECT_NEAR(a[c][r], b[c][r], tolerance) << "element " << c << "," << r;
}

glm::vec3 project(const glm::mat4& p, const glm::vec3& eye) {
  const glm::vec4 clip = p * glm::vec4(eye, 1.0f);
  return glm::vec3(clip) / clip.w;  // the perspective divide
}

TEST(NormalMatrix, TransposeTimesModelViewIsIdentity) {
  glm::mat4 mv = glm::translate(glm::mat4(1.0f), glm::vec3(1, -2, -7));
  mv = glm::rotate(mv, 0.7f, glm::normalize(glm::vec3(1, 2, 3)));
  mv = glm::scale(mv, glm::vec3(2.0f, 0.5f, 3.0f));  // not orthogonal: N differs from M
  mv[1][0] += 0.4f;                                  // and a shear
  const glm::mat3 n = normal_matrix(mv);
  expect_near(glm::transpose(n) * glm::mat3(mv), glm::mat3(1.0f), 1e-5f);
  // N keeps normals perpendicular to transformed tangents.
  const glm::vec3 normal{0, 0, 1}, tangent{1, 1, 0};
  EXPECT_NEAR(glm::dot(n * normal, glm::mat3(mv) * tangent), 0.0f, 1e-5f);
}

TEST(NormalMatrix, EqualsModelViewForRotation) {
  glm::mat4 mv = glm::translate(glm::mat4(1.0f), glm::vec3(0, 0, -6));  // translation is dropped
  mv = glm::rotate(mv, 1.1f, glm::normalize(glm::vec3(-1, 0.5f, 2)));
  expect_near(normal_matrix(mv), glm::mat3(mv), 1e-6f);
}

TEST(NormalMatrix, DiffersFromModelViewForNonUniformScale) {
  const glm::mat4 mv = glm::scale(glm::mat4(1.0f), glm::vec3(1, 4, 1));
  EXPECT_NEAR(normal_matrix(mv)[1][1], 0.25f, 1e-6f);
}

TEST(Projection, KnownPointsMapToTheFrustumFaces) {
  const double fov = 60, aspect = 1.5;
  const glm::mat4 p = projection_matrix(fov, aspect);
  const float z = -10.0f, tan_half = std::tan(glm::radians(30.0f));
  // The frustum's top face y = -z tan(fov/2) maps to y' = +1, its right face to x' = +1.
  EXPECT_NEAR(project(p, {0, -z * tan_half, z}).y, 1.0f, 1e-5f);
  EXPECT_NEAR(project(p, {-z * tan_half * 1.5f, 0, z}).x, 1.0f, 1e-5f);
  // x' = -beta x / z: a point at half the height lands at 0.5.
  EXPECT_NEAR(project(p, {0, -0.5f * z * tan_half, z}).y, 0.5f, 1e-5f);
  // The near and far planes map to depth -1 and +1; the axis to the centre.
  EXPECT_NEAR(project(p, {0, 0, -kNearPlane}).z, -1.0f, 1e-5f);
  EXPECT_NEAR(project(p, {0, 0, -kFarPlane}).z, 1.0f, 1e-4f);
  const glm::vec3 centre = project(p, {0, 0, -5});
  EXPECT_NEAR(centre.x, 0.0f, 1e-6f);
  EXPECT_NEAR(centre.y, 0.0f, 1e-6f);
  // w' = -z: the homogeneous coordinate before the divide.
  EXPECT_NEAR((p * glm::vec4(1, 2, -5, 1)).w, 5.0f, 1e-6f);
}

TEST(Projection, AgreesWithGlmPerspective) {
  const glm::mat4 ours = projection_matrix(45, 4.0 / 3.0);
  const glm::mat4 glm_p = glm::perspective(glm::radians(45.0f), 4.0f / 3.0f, kNearPlane, kFarPlane);
  for (int c = 0; c < 4; ++c)
    for (int r = 0; r < 4; ++r) EXPECT_NEAR(ours[c][r], glm_p[c][r], 1e-5f);
}

TEST(ViewMatrix, PutsTheSceneCentreInFrontOfTheCamera) {
  params::Params::Camera camera;
  camera.distance = 8;
  camera.elevation = 30;
  camera.azimuth = 45;
  const glm::vec4 centre = view_matrix(camera) * glm::vec4(0, 0, 0, 1);
  EXPECT_NEAR(centre.x, 0.0f, 1e-6f);
  EXPECT_NEAR(centre.y, 0.0f, 1e-6f);
  EXPECT_NEAR(centre.z, -8.0f, 1e-6f);
  // Positive elevation tilts the scene's top towards the camera (we look down onto it).
  const glm::vec4 top = view_matrix(camera) * glm::vec4(0, 1, 0, 1);
  EXPECT_GT(top.z, centre.z);
}

}  // namespace
}  // namespace litstream::render
