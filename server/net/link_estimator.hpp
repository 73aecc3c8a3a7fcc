// One viewer's quality tier, chosen from its own socket (docs/performance.md, "Quality per
// link"). Every half second it compares the frames the viewer was sent with those the room
// offered it: when it got fewer than 90%, some were superseded in its outbox and its socket was
// busy writing for most of the window (it cannot keep up), in two windows in a row, it steps
// down to the heaviest tier the bytes it drained in them can carry. Anything less is a stall,
// not a link: a reader that did not get the CPU for a moment (one long write, then a fast link
// drains at once), or this server that did not (frames late, the socket idle). It steps up
// one tier after 2 s with no such window, and only when that tier fits what the link was seen
// to carry, or, once that figure is old (10 s, doubling after each failed try up to 60 s), to
// try again. A client's own cap (max_kbps) bounds the tier and paces the frames. Plain data:
// its session calls it under its own lock; no clock of its own (every call says when).
#pragma once

#include <array>
#include <chrono>
#include <cstddef>
#include <cstdint>
#include <optional>

#include "stream/tier.hpp"

namespace litstream::net {

class LinkEstimator {
 public:
  using Clock = std::chrono::steady_clock;
  static constexpr auto kWindow = std::chrono::milliseconds(500);
  static constexpr auto kStepUpAfter = std::chrono::seconds(2);
  static constexpr auto kFirstRetry = std::chrono::seconds(10);
  static constexpr auto kLongestRetry = std::chrono::seconds(60);

  explicit LinkEstimator(Clock::time_point start);

  // The room handed the viewer a frame; `superseded`: it replaced one never sent. `bytes`: the
  // size of each tier the frame was encoded in (0: not encoded), for what each tier costs.
  void offered(bool superseded, const std::array<std::size_t, stream::kTierCount>& bytes,
               Clock::time_point now);
  // A frame's write to the socket began; then it was written, `bytes` of it.
  void writing(Clock::time_point now);
  void sent(std::size_t bytes, Clock::time_point now);
  // The client's own cap (bytes a second; nullopt: none).
  void set_cap(std::optional<double> bytes_per_second, Clock::time_point now);

  stream::Tier tier() const { return tier_; }  // for live frames
  // The still after a drag goes out in full when the link (and the cap) carry a full frame in
  // half a second; otherwise at tier().
  stream::Tier still_tier() const;
  // How long the next frame must wait for the cap (zero: it may go now).
  Clock::duration cap_wait(Clock::time_point now) const;
  std::uint64_t changes() const { return changes_; }  // tier changes so far

 private:
  void end_window(Clock::time_point now);
  void count_busy(Clock::time_point now);  // the write on, from its start or the window's
  void step_to(stream::Tier tier, Clock::time_point now);
  double frame_bytes(stream::Tier t) const;  // the latest seen, or estimated from another tier
  // The heaviest tier whose frames at `fps` fit in `bytes_per_second` (the lightest if none).
  stream::Tier fitting(double bytes_per_second, double fps) const;
  stream::Tier capped(stream::Tier t) const;  // no heavier than the cap allows

  stream::Tier tier_ = stream::Tier::Full;
  std::uint64_t changes_ = 0;
  // the current window
  Clock::time_point window_start_;
  int offered_ = 0;
  int superseded_ = 0;
  int sent_ = 0;
  double sent_bytes_ = 0.0;
  Clock::duration busy_{};                        // of the window, the time a write was on
  std::optional<Clock::time_point> write_since_;  // the write on now began
  double offered_fps_ = 0.0;                      // of the last window that had frames
  // what the link was seen to carry while it could not keep up (nullopt: never)
  std::optional<double> carried_;
  // the window before this one could not keep up either: what it drained (nullopt: it could)
  std::optional<double> short_before_;
  std::optional<Clock::time_point> headroom_since_;
  Clock::time_point retry_at_;
  Clock::duration retry_after_ = kFirstRetry;
  std::optional<Clock::time_point> stepped_up_at_;
  std::array<double, stream::kTierCount> frame_bytes_{};  // 0: not seen yet
  // the cap
  std::optional<double> cap_;
  Clock::time_point cap_free_at_;  // the bucket: when the bytes sent so far are paid for
};

}  // namespace litstream::net
