#include "stream/frame_drawer.hpp"

#include <algorithm>
#include <chrono>
#include <exception>
#include <optional>
#include <stdexcept>
#include <thread>
#include <utility>

#include "log.hpp"
#include "render/render_errors.hpp"
#include "render/renderer.hpp"
#include "stream/encoder_pool.hpp"
#include "stream/fault_injection.hpp"
#include "stream/frame_state.hpp"
#include "stream/metrics.hpp"
#include "stream/render_log.hpp"
#include "stream/render_scheduler.hpp"
#include "stream/renderer_lifecycle.hpp"
#include "stream/renderer_repair.hpp"

namespace litstream::stream {

void FrameDrawer::draw(RendererSlot& slot, int buffer, std::shared_ptr<Room> room, RenderJob job,
                       SnapshotDone done, ImageEncoding encoding) {
  using Clock = std::chrono::steady_clock;
  const auto start = Clock::now();
  std::optional<FrameFailure> failure;
  std::string error;
  auto& rgba = scheduler_.pixels(buffer);
  const bool own = job.shader && job.shader->sources.own();
  if (own) room->own_frame_begun(start);
  try {
    if (own && repair_.inject_hang())  // test only: as if the driver never returned
      for (;;) std::this_thread::sleep_for(std::chrono::hours(1));
    slot.renderer->render(job.state->params, job.time, rgba,
                          job.shader ? &job.shader->sources : nullptr);
    if (repair_.inject_context_loss())  // test only: handled exactly as a real loss
      throw render::ContextLostError(std::string("GL context lost (injected by ") +
                                     kFaultInjectEnv + ")");
  } catch (const render::FrameInputError& e) {
    failure = FrameFailure::Input;
    error = e.what();
  } catch (const render::ContextLostError& e) {
    failure = FrameFailure::ContextLost;
    error = e.what();
  } catch (const std::exception& e) {
    failure = FrameFailure::Unexplained;
    error = e.what();
  }
  if (own) room->own_frame_ended();
  if (failure) {
    scheduler_.release_buffer(buffer);
    if (done) done(nullptr, "render failed: " + error);
    frame_failed(slot, *room, *failure, error);
    return;
  }
  const double took = std::chrono::duration<double>(Clock::now() - start).count();
  metrics_.render_seconds.observe(took);
  if (job.shader && job.shader->sources.own()) {  // the watchdog (Room::shader_frame)
    const double budget = 1.0 / std::max(1, job.state->params.stream.fps);
    if (const auto back = room->shader_frame(job.shader->version, took, budget))
      log::warn("shader", "room \"" + room->name() + "\": " + back->fallback);
  }
  metrics_.frames_rendered.fetch_add(1, std::memory_order_relaxed);
  repair_.frame_ok(slot);
  if (const auto ended = room->render_ok()) {
    log::info("render", "room \"" + room->name() + "\" renders again after " +
                            std::to_string(ended->frames) + " failed frames in " +
                            seconds_text(Clock::now() - ended->since) + " s");
  }
  encoders_.push(
      EncodeJob{std::move(room), std::move(done), std::move(job), buffer, &rgba, start, encoding});
}

void FrameDrawer::try_shader(RendererSlot& slot, const ShaderTrial& trial) {
  using Clock = std::chrono::steady_clock;
  const auto start = Clock::now();
  std::exception_ptr error;
  try {
    slot.renderer->prepare_shader(*trial.shader, trial.variant);
    // One small frame with it, so that what a driver does only when it first draws (llvmpipe
    // compiles the shaders to machine code then) happens here, not in a room's frame.
    params::Params p;  // the defaults: a built-in texture, no file
    p.stream.width = 32;
    p.stream.height = 32;
    p.shading = trial.variant & 2 ? "fragment" : "vertex";
    p.material.specular_model = trial.variant & 1 ? "blinn" : "phong";
    slot.renderer->render(p, 1.0, slot.probe_frame, trial.shader.get());
  } catch (const render::ContextLostError& e) {  // the renderer's failure, not the shader's
    error = std::make_exception_ptr(std::runtime_error(std::string("render failed: ") + e.what()));
    repair_.frame_failed(slot, FrameFailure::ContextLost, e.what());
  } catch (...) {
    error = std::current_exception();
  }
  // How long the render thread was away from the frames: what a shader change costs the rooms.
  log::debug("render", "shader variant " + std::to_string(trial.variant) +
                           (error ? " refused" : " built and drawn once") + " in " +
                           seconds_text(Clock::now() - start, 3) + " s");
  trial.built(error);
}

void FrameDrawer::send_frame_state(Room& room, const RenderJob& job) {
  try {
    room.publish_state(make_frame_state(job.state->params, job.time, job.seq, job.state->version,
                                        options_.textures, job.json_states),
                       job.pixels);
    metrics_.frame_states.fetch_add(1, std::memory_order_relaxed);
  } catch (const std::exception& e) {  // a frame the format cannot carry: say so, go on
    log_.error("room \"" + room.name() + "\": no frame state: " + e.what());
  }
}

void FrameDrawer::frame_failed(RendererSlot& slot, Room& room, FrameFailure failure,
                               const std::string& error) {
  metrics_.drop(DropReason::Error);
  metrics_.render_failed(failure == FrameFailure::Input         ? RenderFailureCause::Params
                         : failure == FrameFailure::ContextLost ? RenderFailureCause::ContextLost
                                                                : RenderFailureCause::Renderer);
  room.render_failed(error);
  log_.error("room \"" + room.name() + "\": frame failed: " + error);
  repair_.frame_failed(slot, failure, error);
}

}  // namespace litstream::stream
