// A server-drawn viewer's link as its session sees it: the tier its frames go out at (chosen by
// a LinkEstimator from its own socket, or pinned to full), the client's cap, and the tier it
// takes of each frame by the frame's role. Thread safe: the room's threads ask frame_tier() and
// report offers, the session's strand reports writes.
#pragma once

#include <atomic>
#include <boost/asio/steady_timer.hpp>
#include <chrono>
#include <functional>
#include <mutex>
#include <optional>

#include "net/link_estimator.hpp"
#include "stream/frame.hpp"

namespace litstream::net {

class ViewerLink {
 public:
  using Clock = LinkEstimator::Clock;
  ViewerLink() : estimator_(Clock::now()) {}

  // The tier this viewer takes of a frame drawn for `role` (Subscriber::frame_tier).
  stream::Tier frame_tier(stream::FrameRole role) const;
  stream::Tier tier() const { return live_.load(std::memory_order_relaxed); }
  // The frame it is sent of `frame`: its tier, else the nearest encoded (stream/frame.hpp).
  stream::FramePtr pick(const stream::FramePtr& frame) const {
    return stream::frame_at_tier(frame, frame_tier(frame->role));
  }
  void offered(const stream::Frame& frame, bool superseded);  // the room handed it `frame`
  void writing();                                             // a frame's write began (strand)
  void sent(std::size_t bytes);                               // and it went out (strand)
  Clock::duration cap_wait() const;                           // for the cap, before the next one
  // The client's choice (a view message, ?max_kbps=): a cap in kbit/s, or the full tier always.
  void choose(std::optional<double> max_kbps, bool pin_full);

 private:
  void publish_locked();  // the estimator's verdict into the atomics the room reads

  mutable std::mutex mutex_;  // guards estimator_
  LinkEstimator estimator_;
  std::atomic<stream::Tier> live_{stream::Tier::Full};
  std::atomic<stream::Tier> still_{stream::Tier::Full};
  std::atomic<bool> pinned_{false};
};

// Runs `next` (a session's pump, on its strand) once `link`'s cap lets the next frame go: at
// once, or when `timer` (the session's, on its strand) expires. The session's write chain stays
// held meanwhile, so newer frames replace the pending one as ever.
void after_cap(const ViewerLink& link, boost::asio::steady_timer& timer,
               std::function<void()> next);

// Keeps at most a few kB unsent in a viewer's socket (TCP_NOTSENT_LOWAT), so that a write ends
// when its bytes leave, not when they are queued in the kernel: frames wait in the outbox
// (latest wins) instead of in a socket buffer, and the estimator sees the link as it is.
void keep_unsent_small(int fd);
// Lifts that limit again (the kernel's default, none), waking a write that waits on it: when
// the session closes, so that the frame being written goes into the socket buffer and the
// close frame right after it, even to a viewer that is not reading just then.
void lift_unsent_limit(int fd);

}  // namespace litstream::net
