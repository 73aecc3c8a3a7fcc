// Counting repeated log lines per key, one summary per window (see repeat_log_limiter.hpp).
#include "stream/repeat_log_limiter.hpp"

namespace litstream::stream {

bool RepeatLogLimiter::should_log(const std::string& key, Clock::time_point now) {
  const auto [it, first] = keys_.try_emplace(key, Counting{now, 0});
  if (first) return true;
  ++it->second.repeats;
  return false;
}

std::vector<RepeatLogLimiter::Summary> RepeatLogLimiter::take_summaries(Clock::time_point now) {
  std::vector<Summary> out;
  for (auto it = keys_.begin(); it != keys_.end();) {
    Counting& c = it->second;
    if (now - c.since < window_) {
      ++it;
      continue;
    }
    if (c.repeats == 0) {
      it = keys_.erase(it);
      continue;
    }
    out.push_back(Summary{it->first, c.repeats, now - c.since});
    c = Counting{now, 0};
    ++it;
  }
  return out;
}

std::optional<RepeatLogLimiter::Clock::time_point> RepeatLogLimiter::next_due() const {
  std::optional<Clock::time_point> due;
  for (const auto& [key, c] : keys_)
    if (!due || c.since + window_ < *due) due = c.since + window_;
  return due;
}

}  // namespace litstream::stream
