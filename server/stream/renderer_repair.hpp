// What happens when frames fail: RenderRecovery decides, this acts with real renderers (a
// probe frame, ending and rebuilding them, giving up) and keeps what /healthz tells. mutex_
// guards the recovery state, the last error and when it gave up; faults_mutex_ the injected
// faults. Render threads call it, the primary for rebuilds; health() is for any thread.
#pragma once

#include <atomic>
#include <chrono>
#include <mutex>
#include <optional>
#include <string>

#include "stream/fault_injection.hpp"
#include "stream/render_recovery.hpp"
#include "stream/render_types.hpp"

namespace litstream::stream {

class RenderLog;
class RendererLifecycle;
struct Metrics;
struct RendererSlot;

class RendererRepair {
 public:
  using Clock = std::chrono::steady_clock;

  RendererRepair(RendererLifecycle& lifecycle, Metrics& metrics, RenderLog& log);

  // Before the render threads start: reads LITSTREAM_FAULT_INJECT (throws for a spec it does
  // not understand). Without `give_up`, a renderer that cannot be rebuilt fails every frame.
  void start(GiveUp give_up);

  // --- after each frame, on its render thread ---
  bool inject_context_loss();  // test only: true for the frame LITSTREAM_FAULT_INJECT loses
  bool inject_hang();          // test only: frames with a room's own shader hang
  void frame_ok(const RendererSlot& slot);
  void frame_failed(RendererSlot& slot, FrameFailure failure, const std::string& error);

  // --- the primary ---
  bool failing() const { return state_ == RenderRecovery::State::Failing; }
  // Frames failed and none is due to tell whether the renderer works: a probe frame does.
  void probe(RendererSlot& slot);
  Clock::time_point next_attempt() const;
  // Without a renderer, at next_attempt(): true when the rebuilt one drew its probe frame.
  bool rebuild(RendererSlot& slot);
  std::optional<Clock::time_point> gave_up_at() const;
  bool exits_on_give_up() const { return bool(give_up_); }

  RendererHealth health() const;
  std::string last_error() const;

 private:
  void act(RendererSlot& slot, RenderRecovery::Action action);
  // Draws a small frame of default parameters and records whether it rendered; `next`: what
  // the recovery wants done then.
  bool probe_frame(RendererSlot& slot, RenderRecovery::Action& next);
  bool fail_rebuild_now();  // test only
  void rebuild_failed(RendererSlot& slot, const std::string& error);
  void give_up(RendererSlot& slot);
  void publish_health();  // mutex_ held: the renderer_failing gauge and state_

  RendererLifecycle& lifecycle_;
  Metrics& metrics_;
  RenderLog& log_;
  GiveUp give_up_;

  std::mutex faults_mutex_;  // guards faults_: every render thread counts its frames there
  FaultInjection faults_;

  mutable std::mutex mutex_;
  RenderRecovery recovery_;
  std::string last_error_;
  std::optional<Clock::time_point> gave_up_at_;
  std::atomic<RenderRecovery::State> state_{RenderRecovery::State::Ok};  // recovery_'s, unlocked
};

}  // namespace litstream::stream
