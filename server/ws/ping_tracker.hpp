// The heartbeat of one WebSocket viewer, without the socket: when to ping, which pong answers
// which ping (its round-trip time), and when a viewer has missed so many pongs that it is
// closed. Pure and single-threaded: the session calls tick() on its strand every interval
// (kInterval unless --ping-interval says otherwise), with the time.
#pragma once

#include <array>
#include <chrono>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

namespace litstream::ws {

class PingTracker {
 public:
  using Clock = std::chrono::steady_clock;
  static constexpr std::chrono::seconds kInterval{2};  // between ticks, by default
  static constexpr int kMaxMissed = 3;                 // ticks in a row without a pong

  enum class Action {
    Ping,   // send a ping with `payload`, then call ping_written() when its write ends
    Wait,   // the last ping is still being written (Beast takes one at a time): no new one
    Close,  // kMaxMissed pongs missed: close the connection outright
  };
  struct Tick {
    Action action = Action::Wait;
    std::string payload;
  };

  // Every interval, from the first at once: an unanswered ping counts as one missed pong.
  Tick tick(Clock::time_point now);
  void ping_written();
  // A pong came: the round trip of the ping it answers, nullopt when it answers none of
  // the last few (a client may send pongs unasked). Any answer clears the missed count.
  std::optional<Clock::duration> pong(std::string_view payload, Clock::time_point now);
  int missed() const { return missed_; }

 private:
  struct Sent {
    std::uint64_t seq = 0;  // 0: none
    Clock::time_point at;
  };
  // The last few pings: a slow link's pong may come after the next ping went out.
  std::array<Sent, kMaxMissed + 1> sent_{};
  std::uint64_t next_seq_ = 0;
  bool answered_ = true;  // the latest ping was answered (or none was sent)
  bool writing_ = false;
  int missed_ = 0;
};

}  // namespace litstream::ws
