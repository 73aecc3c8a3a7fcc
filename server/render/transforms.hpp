// The matrices of the lecture: camera (view), perspective projection, model rotation, and the
// normal matrix N = transpose(inverse(mat3(MV))). Plain GLM, no GL, so tests can check them.
#pragma once

#include <glm/glm.hpp>

#include "params/params.hpp"

namespace litstream::render {

inline constexpr float kNearPlane = 0.1f;
inline constexpr float kFarPlane = 100.0f;

// Eye coordinates: camera at the origin looking down -z; the scene centre at (0, 0, -distance),
// tilted by `elevation` towards the camera and turned by `azimuth` about its vertical axis.
glm::mat4 view_matrix(const params::Params::Camera& camera);

// The lecture's homogeneous perspective matrix (beta = 1/tan(fov/2); x scaled by 1/aspect).
glm::mat4 projection_matrix(double fov_degrees, double aspect);

// N^T M = I for the upper 3x3 M of the model-view matrix (the lecture's proof).
glm::mat3 normal_matrix(const glm::mat4& model_view);

}  // namespace litstream::render
