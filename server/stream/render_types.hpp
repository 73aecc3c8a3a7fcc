// What the render service's parts and its users share: the options, the renderer's info and
// health as /healthz tells them, a queued snapshot. Plain data: no lock, any thread.
#pragma once

#include <chrono>
#include <cstddef>
#include <exception>
#include <filesystem>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "shader/scene_shader.hpp"
#include "stream/frame.hpp"
#include "stream/render_recovery.hpp"

namespace litstream::stream {

class Room;

// The exit status of a server whose renderer could not be rebuilt (for its supervisor).
inline constexpr int kExitRendererGaveUp = 3;
// The exit status after a frame with a room's own shader hung in the driver for longer than
// kRenderHangLimit (ServerState::fall_back_hung): the room was saved with the lecture's shader.
inline constexpr int kExitRenderHung = 4;
inline constexpr std::chrono::seconds kRenderHangLimit{10};
// After giving up, how long the owner has to stop the service before the process exits anyway.
inline constexpr std::chrono::seconds kGiveUpGrace{10};

// The renderer as /healthz tells it.
struct RendererHealth {
  RenderRecovery::State state = RenderRecovery::State::Ok;
  double failing_seconds = 0.0;  // since the first failure not followed by a good frame
  std::string last_error;        // of the renderer (not of one room's parameters)
  int rebuild_attempts = 0;      // since it started failing
  bool unhealthy = false;        // failing long enough for /healthz to answer 503
};

// Which EGL path the renderer took and what GL reports, for logs and /healthz.
struct RendererInfo {
  std::string
      egl_path;  // e.g. "EGL_EXT_platform_device #1 (NVIDIA)", "EGL_MESA_platform_surfaceless"
  std::string gl_renderer;
  std::string gl_version;
  bool detects_resets = false;  // the context reports GPU resets (GL_KHR_robustness)
  int render_threads = 1;       // drawing now: 2 where a second one draws beside the first
};

struct RenderServiceOptions {
  std::filesystem::path shader_dir;   // GLSL ES 3.00 sources
  std::filesystem::path texture_dir;  // *.jpg textures; may be missing (built-ins only)
  // The texture names in the schema's order: a frame state sends the index of its texture.
  std::vector<std::string> textures;
  int encoder_threads = 2;
  // Render threads: 0 picks (2 on a software renderer with two cores or more, else 1).
  int render_threads = 0;
  // Frames in flight between render and encode (one more per further render thread).
  int rgba_buffers = 3;
  std::size_t max_snapshots = 16;  // queued one-off frames before refusing
};

// Called on an encoder thread with the frame, or with null and the reason it failed.
using SnapshotDone = std::function<void(FramePtr frame, const std::string& error)>;
// Called once on a render thread when the renderer cannot be rebuilt: the owner stops the
// service and exits with kExitRendererGaveUp (within kGiveUpGrace, or the process exits).
using GiveUp = std::function<void(const std::string& why)>;

// A room's new shader tried on the primary render thread before it goes live: one program
// variant built (render::Renderer::prepare_shader) in its renderer, as a frame would build it,
// and drawn once into a 32x32 frame of the default scene.
// `built` gets null, or why it does not build (shader::ShaderCompileError for a compile error).
struct ShaderTrial {
  std::shared_ptr<const shader::SceneShader> shader;
  std::size_t variant = 0;
  std::function<void(std::exception_ptr error)> built;
};

// One frame of a room at animation time `t` (now when nullopt), asked outside the schedule;
// or, with `trial`, no frame but a shader variant built (then `done` only answers a refusal).
struct Snapshot {
  std::shared_ptr<Room> room;
  std::optional<double> t;
  SnapshotDone done;
  ImageEncoding encoding = ImageEncoding::Jpeg;
  std::optional<ShaderTrial> trial{};
};

}  // namespace litstream::stream
