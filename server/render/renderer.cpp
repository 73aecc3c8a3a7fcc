// The renderer: context, programs, meshes, textures and framebuffer wired into one frame
// (see renderer.hpp).
#include "render/renderer.hpp"

#include <GLES3/gl3.h>
// gl2ext.h needs the types of gl3.h: its own block, so that sorting keeps it second.
#include <GLES2/gl2ext.h>  // GL_KHR_robustness tokens

#include <algorithm>
#include <array>
#include <chrono>
#include <list>
#include <stdexcept>
#include <utility>

#include "log.hpp"
#include "render/egl_context.hpp"
#include "render/frame_draws.hpp"
#include "render/gl_error_name.hpp"
#include "render/gpu_mesh.hpp"
#include "render/mesh_data.hpp"
#include "render/render_errors.hpp"
#include "render/render_target.hpp"
#include "render/scene_meshes.hpp"
#include "render/scene_program.hpp"
#include "render/texture_cache.hpp"

namespace litstream::render {

namespace {

std::string gl_string(GLenum name) {
  const auto* s = reinterpret_cast<const char*>(glGetString(name));
  return s ? s : "?";
}

// One GPU mesh per MeshKind, at the index of its kind: the order cannot drift from the enum.
template <std::size_t... Kind>
std::array<GpuMesh, sizeof...(Kind)> make_meshes(std::index_sequence<Kind...>) {
  return {GpuMesh(mesh_data(MeshKind(Kind)))...};
}

// How many rooms' own programs a renderer keeps built (least recently used goes first):
// more than the rooms a server holds by default (--max-rooms 16), so none is rebuilt per frame.
constexpr std::size_t kRoomPrograms = 64;

}  // namespace

struct Renderer::Impl {
  explicit Impl(const RendererOptions& options)
      : context(options.displays_in_use), lecture(SceneSources::from_dir(options.shader_dir)),
        scene_program(lecture, table, true), marker_program(options.shader_dir),
        meshes(make_meshes(std::make_index_sequence<kMeshKinds>())), textures(options.texture_dir) {
    frame.draws.reserve(kSpiralObjects + 2);
  }

  const GpuMesh& mesh(MeshKind kind) const { return meshes[std::size_t(kind)]; }

  // The program of a room's own shader, built (variant by variant) on first use.
  SceneProgram& room_program(const SceneShader& shader) {
    const auto found = std::find_if(room_programs.begin(), room_programs.end(),
                                    [&](const RoomProgram& p) { return p.shader == shader; });
    if (found != room_programs.end()) {
      room_programs.splice(room_programs.begin(), room_programs, found);  // most recent first
    } else {
      SceneSources sources = lecture;
      if (shader.lighting) sources.lighting = {"lighting.glsl", *shader.lighting};
      if (shader.deform) sources.deform = {"deform.glsl", *shader.deform};
      room_programs.push_front({shader, std::make_unique<SceneProgram>(sources, table, false)});
      if (room_programs.size() > kRoomPrograms) room_programs.pop_back();
    }
    return *room_programs.front().program;
  }

  EglContext context;  // first member: created first, destroyed last
  ContextInfo info{context.path(), gl_string(GL_RENDERER), gl_string(GL_VERSION),
                   context.detects_resets()};
  params::ParamTable table;  // which parameters feed which uniforms
  SceneSources lecture;      // the lecture's shader texts, read once
  SceneProgram scene_program;
  struct RoomProgram {
    SceneShader shader;
    std::unique_ptr<SceneProgram> program;
  };
  std::list<RoomProgram> room_programs;  // most recently used first
  MarkerProgram marker_program;
  std::array<GpuMesh, kMeshKinds> meshes;  // indexed by MeshKind
  TextureCache textures;
  RenderTarget target;
  FrameDraws frame;  // what the current frame draws, capacity kept
  RenderStageTimes times;
};

Renderer::Renderer(const RendererOptions& options) : impl_(std::make_unique<Impl>(options)) {
  log::info("render", "EGL path: " + impl_->info.egl_path + "; GL_RENDERER: " +
                          impl_->info.gl_renderer + "; " + impl_->info.gl_version +
                          (impl_->info.reset_notification ? "; reports GPU resets" : ""));
}

Renderer::~Renderer() = default;

const ContextInfo& Renderer::info() const { return impl_->info; }

const RenderStageTimes& Renderer::last_times() const { return impl_->times; }

DisplayId Renderer::display() const { return impl_->context.display(); }

void Renderer::prepare_shader(const SceneShader& shader, std::size_t variant) {
  impl_->room_program(shader).prepare(variant);
}

void Renderer::render(const params::Params& params, double t, RgbaFrame& out,
                      const SceneShader* shader) {
  Impl& r = *impl_;
  using Clock = std::chrono::steady_clock;
  const auto start = Clock::now();
  const int width = params.stream.width, height = params.stream.height;
  const GLuint texture = r.textures.get(params.texture);  // may throw before any GL state changes
  if (shader && !shader->own()) shader = nullptr;
  SceneProgram& program = shader ? r.room_program(*shader) : r.scene_program;
  if (shader) {
    try {  // before any GL state changes, as the texture
      program.prepare(variant_of(params));
    } catch (const std::exception& e) {
      throw FrameInputError(std::string("the room's shader does not build: ") + e.what());
    }
  }

  r.target.begin(width, height, params.render.samples);
  const auto& bg = params.render.background;
  glClearColor(float(bg[0]), float(bg[1]), float(bg[2]), 1.0f);
  glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
  glEnable(GL_DEPTH_TEST);
  glEnable(GL_CULL_FACE);
  glCullFace(GL_BACK);
  glFrontFace(GL_CCW);

  frame_draws(params, t, r.frame);
  glActiveTexture(GL_TEXTURE0);
  glBindTexture(GL_TEXTURE_2D, texture);
  program.use_for_frame(params, r.frame.projection, r.frame.phase);
  for (const Draw& draw : r.frame.draws) {
    if (draw.program == DrawProgram::Marker) {  // last: the scene program is not needed again
      r.marker_program.use(draw.model_view, r.frame.projection, r.frame.marker_colour);
    } else {
      program.set_object(draw.model_view);
    }
    r.mesh(draw.mesh).draw();
  }
  glBindVertexArray(0);

  r.target.resolve();
  // glReadPixels waits for the GPU anyway; finishing first splits draw from readback in time.
  glFinish();
  const auto drawn = Clock::now();
  const std::size_t bytes = std::size_t(width) * std::size_t(height) * 4;
  if (out.pixels.size() != bytes) out.pixels.resize(bytes);
  out.width = width;
  out.height = height;
  glReadPixels(0, 0, width, height, GL_RGBA, GL_UNSIGNED_BYTE, out.pixels.data());
  const auto read = Clock::now();
  r.times.draw_ms = std::chrono::duration<double, std::milli>(drawn - start).count();
  r.times.readback_ms = std::chrono::duration<double, std::milli>(read - drawn).count();
  // A reset may leave no GL error behind (every call after it is a no-op): ask first.
  if (auto reset = r.context.reset_reason()) throw ContextLostError(*reset);
  if (const GLenum error = glGetError(); error != GL_NO_ERROR) {
    const std::string what = gl_error_name(error);
    if (error == GL_CONTEXT_LOST_KHR) throw ContextLostError(what + " while rendering a frame");
    if (auto egl = r.context.egl_failure()) throw ContextLostError(what + ", then " + *egl);
    throw std::runtime_error(what + " while rendering a frame");
  }
}

}  // namespace litstream::render
