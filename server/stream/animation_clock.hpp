// Animation time: advances only while playing, scaled by speed, continuous across pause/resume
// and speed changes. Not thread safe (its Room locks it).
#pragma once

#include <chrono>

namespace litstream::stream {

class AnimationClock {
 public:
  using Clock = std::chrono::steady_clock;

  explicit AnimationClock(Clock::time_point now = Clock::now()) : base_tp_(now) {}

  double time(Clock::time_point now) const {
    if (!playing_) return base_time_;
    return base_time_ + speed_ * std::chrono::duration<double>(now - base_tp_).count();
  }
  bool playing() const { return playing_; }
  double speed() const { return speed_; }

  // Changes play state/speed from `now` on; the time so far is kept.
  void set(bool playing, double speed, Clock::time_point now) {
    base_time_ = time(now);
    base_tp_ = now;
    playing_ = playing;
    speed_ = speed;
  }

 private:
  double base_time_ = 0.0;
  Clock::time_point base_tp_;
  bool playing_ = true;
  double speed_ = 1.0;
};

}  // namespace litstream::stream
