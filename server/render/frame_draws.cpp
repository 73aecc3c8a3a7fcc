// The draw list of a frame (see frame_draws.hpp).
#include "render/frame_draws.hpp"

#include <algorithm>

#include <glm/gtc/matrix_transform.hpp>

#include "render/draw_culling.hpp"
#include "render/transforms.hpp"

namespace litstream::render {

namespace {
glm::vec3 to_vec3(const params::Vec3& v) { return {float(v[0]), float(v[1]), float(v[2])}; }
}  // namespace

glm::mat4 marker_model_view(const params::Params& params) {
  const glm::mat4 at = glm::translate(glm::mat4(1.0f), to_vec3(params.light.position));
  return glm::scale(at, glm::vec3(0.08f));
}

glm::vec3 marker_colour(const params::Params& params) {
  return glm::mix(to_vec3(params.light.diffuse), glm::vec3(1.0f), 0.5f);
}

void frame_draws(const params::Params& params, double t, FrameDraws& out) {
  out.width = params.stream.width;
  out.height = params.stream.height;
  out.projection = projection_matrix(params.camera.fov, double(out.width) / out.height);
  out.phase = float(params.animation.speed * t);
  out.deform = float(params.animation.deform);
  out.background = to_vec3(params.render.background);
  out.marker_colour = marker_colour(params);

  thread_local std::vector<DrawItem> objects;
  layout_scene(params, t, objects);
  const glm::mat4 view = view_matrix(params.camera);
  const CullView cull{out.projection, out.height, out.deform};
  out.draws.clear();
  for (const DrawItem& item : objects) {
    const glm::mat4 model_view = view * item.model;
    if (culled(item.mesh, model_view, cull)) continue;
    out.draws.push_back(
        {level_of_detail(item.mesh, model_view, cull), DrawProgram::Scene, model_view});
  }
  // Front to back (eye-space z of each centre, nearest first): the depth test then rejects
  // hidden pixels before they are shaded. Depth decides the picture, not the order.
  std::stable_sort(out.draws.begin(), out.draws.end(), [](const Draw& a, const Draw& b) {
    return a.model_view[3][2] > b.model_view[3][2];
  });
  if (params.light.marker)
    out.draws.push_back({MeshKind::SmallSphere, DrawProgram::Marker, marker_model_view(params)});
}

}  // namespace litstream::render
