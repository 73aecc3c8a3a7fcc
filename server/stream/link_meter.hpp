// What one viewer's socket has taken lately: frames and bytes a second over the last whole
// second (or longer, when nothing was sent for a while), in all, and the frames dropped for a
// busy socket. Its session counts each write on its strand and each drop where it happens;
// anyone may read (the viewer list): a mutex held for a few additions, never across a write.
#pragma once

#include <atomic>
#include <chrono>
#include <cstddef>
#include <cstdint>
#include <mutex>

#include "stream/viewer_report.hpp"

namespace litstream::stream {

class LinkMeter {
 public:
  using Clock = std::chrono::steady_clock;
  static constexpr std::chrono::seconds kWindow{1};

  struct Rates {
    double fps = 0.0;
    double bytes_per_second = 0.0;
    std::uint64_t frames = 0;  // in all
  };

  // `start`: when the viewer connected.
  explicit LinkMeter(Clock::time_point start = Clock::now())
      : connected_(start), window_start_(start) {}
  void sent(std::size_t bytes, Clock::time_point now = Clock::now());
  void dropped() { dropped_.fetch_add(1, std::memory_order_relaxed); }  // any thread
  std::uint64_t dropped_count() const { return dropped_.load(std::memory_order_relaxed); }
  Rates rates(Clock::time_point now = Clock::now()) const;
  // A report with the rates, frames, drops and time connected; the session adds the rest.
  ViewerReport report(ViewerKind kind, Clock::time_point now = Clock::now()) const;

 private:
  void roll_locked(Clock::time_point now) const;  // a window of kWindow or more ends at `now`

  const Clock::time_point connected_;
  std::atomic<std::uint64_t> dropped_{0};
  // Reading the rates ends a window that is over, so all of it changes on reads too.
  mutable std::mutex mutex_;  // everything below
  mutable Clock::time_point window_start_;
  mutable std::uint64_t window_frames_ = 0;
  mutable std::uint64_t window_bytes_ = 0;
  mutable Rates last_;
};

}  // namespace litstream::stream
