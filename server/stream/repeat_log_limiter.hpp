// Rate limit for a log line that repeats (a frame failing at 30 fps): the first occurrence of
// a key is logged, repeats are only counted, and once per window one summary says how many
// there were. Not thread safe: one owner (the render thread).
#pragma once

#include <chrono>
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace litstream::stream {

class RepeatLogLimiter {
 public:
  using Clock = std::chrono::steady_clock;

  explicit RepeatLogLimiter(Clock::duration window = std::chrono::seconds(10)) : window_(window) {}

  // One occurrence of `key` at `now`: true when it is to be logged (no occurrence of the key
  // is being counted), false when it was counted for the next summary.
  bool should_log(const std::string& key, Clock::time_point now);

  struct Summary {
    std::string key;
    std::uint64_t repeats = 0;  // occurrences not logged
    Clock::duration over{};     // in this much time
  };
  // One summary for each key whose window ended by `now` with repeats; each such key starts a
  // new window. A key without repeats in a whole window is forgotten: its next occurrence is
  // logged again.
  std::vector<Summary> take_summaries(Clock::time_point now);
  // When take_summaries has something to do next (nullopt: no key is counted).
  std::optional<Clock::time_point> next_due() const;

  Clock::duration window() const { return window_; }

 private:
  struct Counting {
    Clock::time_point since;
    std::uint64_t repeats = 0;
  };
  Clock::duration window_;
  std::map<std::string, Counting> keys_;
};

}  // namespace litstream::stream
