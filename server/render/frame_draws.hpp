// What one frame draws, on the CPU from the parameters and the time: the projection, each draw's
// mesh, program and model-view matrix, and the uniforms shared by every draw. The renderer draws
// exactly this list, and the browser renderer gets the same list as a frame state
// (stream/frame_state.hpp), so the two cannot place anything differently. No GL.
#pragma once

#include <cstdint>
#include <vector>

#include <glm/glm.hpp>

#include "params/params.hpp"
#include "render/scene_layout.hpp"

namespace litstream::render {

enum class DrawProgram : std::uint8_t { Scene, Marker };  // textured + lit, or the light marker

struct Draw {
  MeshKind mesh;
  DrawProgram program;
  glm::mat4 model_view;  // eye coordinates
};

struct FrameDraws {
  int width = 0;
  int height = 0;
  glm::mat4 projection{1.0f};
  float phase = 0.0f;   // uPhase: animation.speed * t
  float deform = 0.0f;  // uDeform: animation.deform
  glm::vec3 background{0.0f};
  glm::vec3 marker_colour{0.0f};  // the marker program's uColor
  std::vector<Draw> draws;        // scene objects first, then the marker (when shown)
};

// Fills `out` (its draw list's capacity is kept) for `params` at animation time `t`.
void frame_draws(const params::Params& params, double t, FrameDraws& out);

// The light marker: a small sphere at light.position (eye coordinates), unlit, its colour
// halfway between the light's diffuse colour and white.
glm::mat4 marker_model_view(const params::Params& params);
glm::vec3 marker_colour(const params::Params& params);

}  // namespace litstream::render
