#include "net/viewer_link.hpp"

#include <netinet/in.h>
#include <netinet/tcp.h>
#include <sys/socket.h>

#include <limits>

namespace litstream::net {

using stream::FrameRole;
using stream::Tier;

Tier ViewerLink::frame_tier(FrameRole role) const {
  if (pinned_.load(std::memory_order_relaxed)) return Tier::Full;
  switch (role) {
    case FrameRole::Interactive:  // a drag: motion first
      return stream::lighter_of(tier(), Tier::Lighter);
    case FrameRole::Still:  // after the drag: sharp, where the link takes it
      return still_.load(std::memory_order_relaxed);
    case FrameRole::Live: break;
  }
  return tier();
}

void ViewerLink::offered(const stream::Frame& frame, bool superseded) {
  std::array<std::size_t, stream::kTierCount> bytes{};  // a drag's or a still's say nothing
  if (frame.role == FrameRole::Live) {                  // of what a tier costs in motion
    bytes[static_cast<std::size_t>(frame.tier)] = frame.image.size();
    for (const auto& other : frame.tiers)
      if (other) bytes[static_cast<std::size_t>(other->tier)] = other->image.size();
  }
  std::lock_guard lock(mutex_);
  estimator_.offered(superseded, bytes, Clock::now());
  publish_locked();
}

void ViewerLink::writing() {
  std::lock_guard lock(mutex_);
  estimator_.writing(Clock::now());
}

void ViewerLink::sent(std::size_t bytes) {
  std::lock_guard lock(mutex_);
  estimator_.sent(bytes, Clock::now());
  publish_locked();
}

LinkEstimator::Clock::duration ViewerLink::cap_wait() const {
  std::lock_guard lock(mutex_);
  return estimator_.cap_wait(Clock::now());
}

void ViewerLink::choose(std::optional<double> max_kbps, bool pin_full) {
  pinned_.store(pin_full, std::memory_order_relaxed);
  std::optional<double> cap;
  if (max_kbps) cap = *max_kbps * 1000.0 / 8.0;  // bytes a second
  std::lock_guard lock(mutex_);
  estimator_.set_cap(cap, Clock::now());
  publish_locked();
}

void ViewerLink::publish_locked() {
  live_.store(estimator_.tier(), std::memory_order_relaxed);
  still_.store(estimator_.still_tier(), std::memory_order_relaxed);
}

void after_cap(const ViewerLink& link, boost::asio::steady_timer& timer,
               std::function<void()> next) {
  const auto wait = link.cap_wait();
  if (wait <= LinkEstimator::Clock::duration::zero()) return next();
  timer.expires_after(wait);
  timer.async_wait([next = std::move(next)](const boost::system::error_code& ec) {
    if (!ec) next();  // cancelled: the session ended
  });
}

void keep_unsent_small(int fd) {
  const int bytes = 16 * 1024;
  // Best effort: without it (an old kernel) the link only looks faster than it is for a while.
  (void)::setsockopt(fd, IPPROTO_TCP, TCP_NOTSENT_LOWAT, &bytes, sizeof bytes);
}

void lift_unsent_limit(int fd) {
  const int none = std::numeric_limits<int>::max();  // Linux wakes the socket's writers on a change
  (void)::setsockopt(fd, IPPROTO_TCP, TCP_NOTSENT_LOWAT, &none, sizeof none);
}

}  // namespace litstream::net
