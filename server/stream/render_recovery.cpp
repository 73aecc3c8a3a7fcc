// The renderer's failure and recovery state machine (see render_recovery.hpp).
#include "stream/render_recovery.hpp"

#include <algorithm>

namespace litstream::stream {

void RenderRecovery::frame_ok() {
  if (state_ == State::GaveUp) return;
  state_ = State::Ok;
  failing_since_.reset();
  unexplained_ = 0;
  attempts_ = 0;
}

RenderRecovery::Action RenderRecovery::frame_failed(FrameFailure failure, Clock::time_point now) {
  if (failure == FrameFailure::Input || state_ == State::Lost || state_ == State::GaveUp)
    return Action::None;
  if (!failing_since_) failing_since_ = now;
  if (failure == FrameFailure::ContextLost) return lose(now);
  state_ = State::Failing;
  if (++unexplained_ < limits_.unexplained_before_probe) return Action::None;
  unexplained_ = 0;
  return Action::Probe;
}

RenderRecovery::Action RenderRecovery::probe_done(bool renderer_works, Clock::time_point now) {
  if (state_ == State::Lost || state_ == State::GaveUp) return Action::None;
  if (!renderer_works) return lose(now);
  frame_ok();
  return Action::None;
}

RenderRecovery::Action RenderRecovery::recreate_failed(Clock::time_point now) {
  if (state_ != State::Lost) return Action::None;
  ++attempts_;
  if (now - *failing_since_ >= limits_.give_up_after) {
    state_ = State::GaveUp;
    return Action::GiveUp;
  }
  next_attempt_ = now + backoff();
  return Action::None;
}

void RenderRecovery::recreated() {
  if (state_ != State::Lost) return;
  ++attempts_;
  // Not Ok yet: that takes a good frame. Failing again counts from the same first failure.
  state_ = State::Failing;
  unexplained_ = 0;
}

bool RenderRecovery::unhealthy(Clock::time_point now) const {
  return state_ == State::GaveUp ||
         (failing_since_ && now - *failing_since_ >= limits_.unhealthy_after);
}

RenderRecovery::Action RenderRecovery::lose(Clock::time_point now) {
  if (now - *failing_since_ >= limits_.give_up_after) {
    state_ = State::GaveUp;
    return Action::GiveUp;
  }
  state_ = State::Lost;
  next_attempt_ = now + backoff();
  return Action::Recreate;
}

RenderRecovery::Clock::duration RenderRecovery::backoff() const {
  if (attempts_ == 0) return Clock::duration::zero();  // the first rebuild at once
  const int doublings = std::min(attempts_ - 1, 20);
  return std::min<Clock::duration>(limits_.first_backoff * (1LL << doublings), limits_.max_backoff);
}

const char* state_name(RenderRecovery::State state) {
  switch (state) {
    case RenderRecovery::State::Ok: return "ok";
    case RenderRecovery::State::Failing: return "failing";
    case RenderRecovery::State::Lost: return "recreating";
    case RenderRecovery::State::GaveUp: return "gave_up";
  }
  return "?";
}

}  // namespace litstream::stream
