// The CPU this server process uses: cores kept busy (user + system time of all its threads,
// getrusage) over the last few seconds, for the teacher's load panel. Sampled when asked:
// no thread of its own. Thread safe.
#pragma once

#include <chrono>
#include <deque>
#include <mutex>

namespace litstream::net {

class ProcessCpu {
 public:
  using Clock = std::chrono::steady_clock;
  // The window a sample averages over, at least (shorter only right after the start).
  static constexpr auto kWindow = std::chrono::seconds(5);

  struct Sample {
    double cores_busy = 0.0;  // CPU seconds per second: 1.0 is one core fully busy
    double window_s = 0.0;    // the wall-clock span that was averaged over
  };

  ProcessCpu();
  // The average since the newest earlier sample at least kWindow old (else the oldest).
  Sample sample();

 private:
  struct Reading {
    Clock::time_point at;
    double cpu_s = 0.0;
  };
  static Reading read_now();

  std::mutex mutex_;  // guards readings_
  std::deque<Reading> readings_;
};

}  // namespace litstream::net
