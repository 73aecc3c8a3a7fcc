// What a viewer (WebSocket or MJPEG session) receives from its room. Called from the encoder
// and request threads: implementations must not block (store the latest, wake their socket).
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <string>

#include "params/params.hpp"
#include "shader/scene_shader.hpp"
#include "stream/frame.hpp"
#include "stream/frame_state.hpp"
#include "stream/render_choice.hpp"
#include "stream/viewer_report.hpp"

namespace litstream::stream {

// An immutable snapshot of a room's parameters.
struct ParamsState {
  std::uint64_t version = 0;
  params::Params params;
  std::string json;     // the parameter document as JSON text
  std::string message;  // the "params" message of it (protocol::ParamsMessage), built once
};
using ParamsStatePtr = std::shared_ptr<const ParamsState>;

// An immutable snapshot of a room's shader: its own lighting.glsl / deform.glsl texts
// (nullopt: the lecture's file), versioned apart from the parameters.
struct ShaderState {
  std::uint64_t version = 1;
  shader::SceneShader sources;
  // Why the room went back to the lecture's shader by itself (the watchdog, Room::shader_frame);
  // "" when this state is what someone applied.
  std::string fallback = {};
};
using ShaderStatePtr = std::shared_ptr<const ShaderState>;

// How the teacher holds a room (docs/classroom.md): locked (only the admin may change its
// parameters), the room whose scene its students are shown now (empty: their own) and who
// the teacher wants to draw the pictures.
struct ClassState {
  bool locked = false;
  std::string spotlight;
  RenderChoice render = RenderChoice::Server;
  bool operator==(const ClassState&) const = default;
};

class Subscriber {
 public:
  virtual ~Subscriber() = default;
  // Read by the render thread whenever a frame is due: must be cheap and thread safe.
  virtual ViewMode view_mode() const { return ViewMode::Server; }
  // The JPEG tier it takes of a frame for `role` (stream/tier.hpp); read like view_mode().
  virtual Tier frame_tier(FrameRole /*role*/) const { return Tier::Full; }
  virtual void on_frame(FramePtr frame) = 0;               // in ViewMode::Server only
  virtual void on_frame_state(FrameStatePtr /*state*/) {}  // in the browser modes only
  virtual void on_params(ParamsStatePtr state) = 0;
  // The room's shader changed (a new version: its own texts, or back to the lecture's).
  virtual void on_shader(ShaderStatePtr /*state*/) {}
  // The room was deleted: end the connection (WebSocket close, end of the MJPEG stream).
  virtual void on_room_closed() {}
  // The room's frames stopped rendering ("render failed: why"): told once when that starts,
  // and to a viewer joining while it lasts. Frames simply resume when they render again.
  virtual void on_render_error(const std::string& /*message*/) {}
  // The room was locked or unlocked, a spotlight began or ended, or the class's render setting
  // changed; told to a viewer joining while any differs from ClassState{}.
  virtual void on_class_state(const ClassState& /*state*/) {}
  // Its link as measured now (stream/viewer_report.hpp); nullopt for a viewer that measures
  // none. Called from request threads: thread safe, never waiting for the socket.
  virtual std::optional<ViewerReport> report() const { return std::nullopt; }
};

}  // namespace litstream::stream
