// What the render threads do about failing frames, as a state machine without GL: which
// failures point at the renderer rather than at one room's parameters, when to rebuild the
// renderer (EGL context + GL objects), how long to back off between tries, and when to give up
// so that the process exits and its supervisor starts a fresh one.
#pragma once

#include <chrono>
#include <optional>

namespace litstream::stream {

enum class FrameFailure {
  Input,        // explained by the frame's parameters (render::FrameInputError)
  Unexplained,  // a GL error or anything else: the renderer may be at fault
  ContextLost,  // the context was reset or lost (render::ContextLostError)
};

// Without a working renderer for this long, the server gives up and exits non-zero: long
// enough to ride out a GPU reset or a driver restart, short enough that a replica that
// cannot render does not keep its viewers (and a load balancer's traffic) for long.
inline constexpr std::chrono::seconds kRendererGiveUpAfter{30};

struct RecoveryLimits {
  // Unexplained failures in a row (no good frame between them) before the renderer is
  // tested with a probe frame of default parameters.
  int unexplained_before_probe = 3;
  std::chrono::milliseconds first_backoff{100};  // between rebuilds, doubling
  std::chrono::milliseconds max_backoff{2000};
  std::chrono::milliseconds give_up_after = kRendererGiveUpAfter;
  // Failing this long makes /healthz answer 503 (a single bad frame does not).
  std::chrono::milliseconds unhealthy_after{5000};
};

class RenderRecovery {
 public:
  using Clock = std::chrono::steady_clock;
  enum class State { Ok, Failing, Lost, GaveUp };  // Lost: no renderer, rebuilding
  enum class Action { None, Probe, Recreate, GiveUp };

  explicit RenderRecovery(RecoveryLimits limits = {}) : limits_(limits) {}

  // A frame rendered: the renderer works.
  void frame_ok();
  // A frame failed. Probe: draw a probe frame and call probe_done. Recreate: tear the
  // renderer down and try to create one at next_attempt(). GiveUp: exit for the supervisor.
  Action frame_failed(FrameFailure failure, Clock::time_point now);
  // The probe frame's result: if it rendered, the failures were the frames' own.
  Action probe_done(bool renderer_works, Clock::time_point now);
  // After Recreate, at next_attempt(): the new renderer could not be created (None: try
  // again at next_attempt(); GiveUp) or it could.
  Action recreate_failed(Clock::time_point now);
  void recreated();

  State state() const { return state_; }
  // The first failure not followed by a good frame (nullopt while Ok).
  std::optional<Clock::time_point> failing_since() const { return failing_since_; }
  Clock::time_point next_attempt() const { return next_attempt_; }
  int attempts() const { return attempts_; }  // rebuilds tried since the renderer failed
  bool unhealthy(Clock::time_point now) const;
  const RecoveryLimits& limits() const { return limits_; }

 private:
  Action lose(Clock::time_point now);
  Clock::duration backoff() const;

  RecoveryLimits limits_;
  State state_ = State::Ok;
  std::optional<Clock::time_point> failing_since_;
  int unexplained_ = 0;
  int attempts_ = 0;
  Clock::time_point next_attempt_{};
};

const char* state_name(RenderRecovery::State state);  // "ok", "failing", "recreating", "gave_up"

}  // namespace litstream::stream
