// The headless renderer: owns the EGL context and every GL object, draws the scene for given
// parameters at animation time t, and reads the frame back. Use it from one thread only.
#pragma once

#include <cstdint>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "params/params.hpp"
#include "shader/scene_shader.hpp"

namespace litstream::render {

// An RGBA8 frame as read back from GL: rows bottom-up (row 0 is the bottom of the picture).
struct RgbaFrame {
  int width = 0;
  int height = 0;
  std::vector<std::uint8_t> pixels;  // width * height * 4, reused between frames
};

// Where the last Renderer::render went, wall clock: drawing until the GPU finished (glFinish)
// and reading the pixels back (glReadPixels), milliseconds. For `litstream bench`.
struct RenderStageTimes {
  double draw_ms = 0.0;
  double readback_ms = 0.0;
};

using shader::SceneShader;  // a room's own shader texts (shader/scene_shader.hpp)

// An EGL display, opaque here (EGLDisplay): which one a renderer draws on.
using DisplayId = void*;

struct RendererOptions {
  std::filesystem::path shader_dir;   // GLSL ES 3.00 sources
  std::filesystem::path texture_dir;  // *.jpg textures; may be missing (built-ins only)
  // Displays that other renderers of this process draw on: this one takes another EGL path.
  std::vector<DisplayId> displays_in_use = {};
};

// Which EGL path was taken and what GL reports, for logs and /healthz.
struct ContextInfo {
  std::string egl_path;  // e.g. "EGL_EXT_platform_device #1 (NVIDIA)", "surfaceless", "default"
  std::string gl_renderer;
  std::string gl_version;
  bool reset_notification = false;  // the context reports GPU resets (GL_KHR_robustness)
};

class Renderer {
 public:
  // Throws std::runtime_error listing every EGL path tried and why it failed, or naming the
  // shader file, line and driver log of a compile/link error.
  explicit Renderer(const RendererOptions& options);
  ~Renderer();
  Renderer(const Renderer&) = delete;
  Renderer& operator=(const Renderer&) = delete;

  // Draws `params` at animation time `t` (seconds) at params.stream.width x height and reads
  // the frame into `out` (resized only when the size changes). The animation phase is
  // animation.speed * t; animation.playing is for the caller's clock (a paused room keeps
  // passing the same t), it is not read here. The same params and t give the same pixels.
  // Throws (render_errors.hpp) FrameInputError for a texture that cannot be loaded (the
  // renderer stays usable), ContextLostError when the context was reset or lost (the renderer
  // is unusable: make a new one), std::runtime_error for another GL error.
  // `shader`: a room's own texts (null or none own: the lecture's); its program is built on first
  // use and kept for the next frames; one that does not build throws FrameInputError.
  void render(const params::Params& params, double t, RgbaFrame& out,
              const SceneShader* shader = nullptr);
  // Builds `shader`'s program variant `variant` (render/scene_program.hpp: 0..3) now, as
  // render() would: throws ShaderCompileError (render/shader_program.hpp) or
  // std::runtime_error (a link error) when it does not build.
  void prepare_shader(const SceneShader& shader, std::size_t variant);

  const ContextInfo& info() const;
  const RenderStageTimes& last_times() const;
  DisplayId display() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace litstream::render
