#include "stream/renderer_repair.hpp"

#include <cstdlib>
#include <exception>
#include <stdexcept>
#include <utility>

#include "log.hpp"
#include "params/params.hpp"
#include "render/renderer.hpp"
#include "stream/metrics.hpp"
#include "stream/render_log.hpp"
#include "stream/renderer_lifecycle.hpp"

namespace litstream::stream {

RendererRepair::RendererRepair(RendererLifecycle& lifecycle, Metrics& metrics, RenderLog& log)
    : lifecycle_(lifecycle), metrics_(metrics), log_(log) {}

void RendererRepair::start(GiveUp give_up) {
  give_up_ = std::move(give_up);
  if (const char* spec = std::getenv(kFaultInjectEnv); spec && *spec) {
    faults_ = FaultInjection::parse(spec);  // throws for a spec it does not understand
    log::warn("render", std::string("FAULT INJECTION ACTIVE (") + kFaultInjectEnv + "=" + spec +
                            "): " + faults_.describe() + ". For tests only: never in production.");
  }
}

bool RendererRepair::inject_hang() {
  std::lock_guard lock(faults_mutex_);
  return faults_.hang_own_shader();
}

bool RendererRepair::inject_context_loss() {
  std::lock_guard lock(faults_mutex_);
  return faults_.lose_context_now();
}

bool RendererRepair::fail_rebuild_now() {
  std::lock_guard lock(faults_mutex_);
  return faults_.fail_recreate_now();
}

void RendererRepair::frame_ok(const RendererSlot& slot) {
  // A good frame of a renderer that was ended meanwhile says nothing about the new one.
  if (state_ == RenderRecovery::State::Ok || slot.epoch != lifecycle_.epoch()) return;
  std::lock_guard lock(mutex_);
  recovery_.frame_ok();
  publish_health();
}

void RendererRepair::frame_failed(RendererSlot& slot, FrameFailure failure,
                                  const std::string& error) {
  RenderRecovery::Action action;
  {
    std::lock_guard lock(mutex_);
    if (failure != FrameFailure::Input) last_error_ = error;
    action = recovery_.frame_failed(failure, Clock::now());
    publish_health();
  }
  act(slot, action);
}

void RendererRepair::probe(RendererSlot& slot) { act(slot, RenderRecovery::Action::Probe); }

void RendererRepair::act(RendererSlot& slot, RenderRecovery::Action action) {
  switch (action) {
    case RenderRecovery::Action::None: return;
    case RenderRecovery::Action::Probe: {
      RenderRecovery::Action next;
      const bool works = probe_frame(slot, next);
      log_.error(works ? "frames failed without a known cause, but a probe frame with default "
                         "parameters renders: the renderer works, the failures are those rooms' own"
                       : "a probe frame with default parameters fails too: the renderer is broken");
      return act(slot, next);
    }
    case RenderRecovery::Action::Recreate:
      log::error("render", "the renderer is unusable (" + last_error() +
                               "): tearing down the EGL context and GL objects to rebuild them");
      return lifecycle_.end_all(slot);
    case RenderRecovery::Action::GiveUp: return give_up(slot);
  }
}

bool RendererRepair::probe_frame(RendererSlot& slot, RenderRecovery::Action& next) {
  params::Params p;  // the defaults: a built-in texture, no file
  p.stream.width = 64;
  p.stream.height = 64;
  bool works = false;
  std::string error = "no renderer";
  if (slot.renderer) {
    try {
      slot.renderer->render(p, 0.0, slot.probe_frame);
      works = true;
    } catch (const std::exception& e) {
      error = e.what();
    }
  }
  std::lock_guard lock(mutex_);
  if (!works) last_error_ = "probe frame: " + error;
  next = recovery_.probe_done(works, Clock::now());
  publish_health();
  return works;
}

RendererRepair::Clock::time_point RendererRepair::next_attempt() const {
  std::lock_guard lock(mutex_);
  return recovery_.next_attempt();
}

bool RendererRepair::rebuild(RendererSlot& slot) {
  log_.summaries(Clock::now());
  std::unique_ptr<render::Renderer> renderer;
  try {
    if (fail_rebuild_now())
      throw std::runtime_error(std::string("cannot create the renderer (injected by ") +
                               kFaultInjectEnv + ")");
    renderer = lifecycle_.build();
  } catch (const std::exception& e) {
    rebuild_failed(slot, e.what());
    return false;
  }
  lifecycle_.install(slot, std::move(renderer));
  metrics_.render_recoveries.fetch_add(1, std::memory_order_relaxed);
  std::string took;
  int attempts = 0;
  {
    std::lock_guard lock(mutex_);
    recovery_.recreated();
    attempts = recovery_.attempts();
    const auto now = Clock::now();
    took = seconds_text(now - recovery_.failing_since().value_or(now));
    publish_health();
  }
  // The rebuilt renderer proves itself at once, even when no room is watched.
  RenderRecovery::Action next;
  if (!probe_frame(slot, next)) {
    log_.error("the rebuilt renderer fails a probe frame: " + last_error());
    act(slot, next);
    return false;
  }
  log::info("render", "renderer rebuilt (attempt " + std::to_string(attempts) + ", " + took +
                          " s after the first failure) and drawing again");
  lifecycle_.proved(slot);
  return true;
}

void RendererRepair::rebuild_failed(RendererSlot& slot, const std::string& error) {
  metrics_.render_recreate_failures.fetch_add(1, std::memory_order_relaxed);
  RenderRecovery::Action next;
  {
    std::lock_guard lock(mutex_);
    last_error_ = error;
    next = recovery_.recreate_failed(Clock::now());
    publish_health();
  }
  log_.error("rebuilding the renderer failed: " + error);
  if (next == RenderRecovery::Action::GiveUp) give_up(slot);
}

void RendererRepair::give_up(RendererSlot& slot) {
  const auto now = Clock::now();
  {
    std::lock_guard lock(mutex_);
    gave_up_at_ = now;
  }
  lifecycle_.end_all(slot);
  std::string why;
  {
    std::lock_guard lock(mutex_);
    why = "no working renderer for " + seconds_text(now - recovery_.failing_since().value_or(now)) +
          " s after " + std::to_string(recovery_.attempts()) +
          " rebuild attempts (last error: " + last_error_ + ")";
    publish_health();
  }
  log::error("render",
             "FATAL: " + why +
                 (give_up_ ? "; exiting with status " + std::to_string(kExitRendererGaveUp) +
                                 " for the supervisor to restart the server"
                           : "; every frame fails from now on"));
  if (give_up_) give_up_(why);
}

std::optional<RendererRepair::Clock::time_point> RendererRepair::gave_up_at() const {
  std::lock_guard lock(mutex_);
  return gave_up_at_;
}

RendererHealth RendererRepair::health() const {
  const auto now = Clock::now();
  std::lock_guard lock(mutex_);
  RendererHealth h;
  h.state = recovery_.state();
  if (const auto since = recovery_.failing_since())
    h.failing_seconds = std::chrono::duration<double>(now - *since).count();
  if (h.state != RenderRecovery::State::Ok) h.last_error = last_error_;
  h.rebuild_attempts = recovery_.attempts();
  h.unhealthy = recovery_.unhealthy(now);
  return h;
}

std::string RendererRepair::last_error() const {
  std::lock_guard lock(mutex_);
  return last_error_;
}

void RendererRepair::publish_health() {
  state_ = recovery_.state();
  metrics_.renderer_failing.store(recovery_.state() == RenderRecovery::State::Ok ? 0 : 1,
                                  std::memory_order_relaxed);
}

}  // namespace litstream::stream
