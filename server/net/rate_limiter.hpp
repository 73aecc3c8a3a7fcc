// A token bucket: `rate` actions a second on average, bursts of up to `burst` at once. One per
// connection limits what a single client can make the server do (parameter changes fan out to
// every viewer of the room) without slowing a person dragging a slider. Not thread safe: each
// connection uses its own from its strand.
#pragma once

#include <algorithm>
#include <chrono>

namespace litstream::net {

class RateLimiter {
 public:
  using Clock = std::chrono::steady_clock;

  // rate <= 0: no limit.
  explicit RateLimiter(double rate = 0.0, double burst = 0.0)
      : rate_(rate), burst_(std::max(1.0, burst)), tokens_(burst_) {}

  bool limited() const { return rate_ > 0.0; }

  // Takes one token; false when there is none (the action must be refused).
  bool try_take(Clock::time_point now) {
    if (!limited()) return true;
    refill(now);
    if (tokens_ < 1.0) return false;
    tokens_ -= 1.0;
    return true;
  }

  // The bucket is full again: it is the same as a new one (a table of buckets may drop it).
  bool idle(Clock::time_point now) {
    refill(now);
    return tokens_ >= burst_;
  }

  // How long until a token is there again (zero when one is there now).
  std::chrono::milliseconds retry_after(Clock::time_point now) {
    if (!limited()) return std::chrono::milliseconds(0);
    refill(now);
    if (tokens_ >= 1.0) return std::chrono::milliseconds(0);
    const double seconds = (1.0 - tokens_) / rate_;
    return std::chrono::milliseconds(static_cast<long long>(seconds * 1000.0) + 1);
  }

 private:
  void refill(Clock::time_point now) {
    if (last_ != Clock::time_point{}) {
      const double elapsed = std::chrono::duration<double>(now - last_).count();
      if (elapsed > 0.0) tokens_ = std::min(burst_, tokens_ + elapsed * rate_);
    }
    if (now > last_) last_ = now;
  }

  double rate_;
  double burst_;
  double tokens_;
  Clock::time_point last_{};
};

}  // namespace litstream::net
