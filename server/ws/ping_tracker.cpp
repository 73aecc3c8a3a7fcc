#include "ws/ping_tracker.hpp"

#include <charconv>

namespace litstream::ws {

PingTracker::Tick PingTracker::tick(Clock::time_point now) {
  if (!answered_) ++missed_;
  if (missed_ >= kMaxMissed) return {Action::Close, {}};
  if (writing_) return {Action::Wait, {}};
  const std::uint64_t seq = ++next_seq_;
  sent_[seq % sent_.size()] = {seq, now};
  answered_ = false;
  writing_ = true;
  return {Action::Ping, std::to_string(seq)};
}

void PingTracker::ping_written() { writing_ = false; }

std::optional<PingTracker::Clock::duration> PingTracker::pong(std::string_view payload,
                                                              Clock::time_point now) {
  std::uint64_t seq = 0;
  const auto [end, ec] = std::from_chars(payload.data(), payload.data() + payload.size(), seq);
  if (ec != std::errc{} || end != payload.data() + payload.size() || seq == 0) return std::nullopt;
  Sent& s = sent_[seq % sent_.size()];
  if (s.seq != seq) return std::nullopt;
  s.seq = 0;  // a second pong for it answers nothing
  missed_ = 0;
  if (seq == next_seq_) answered_ = true;
  return now - s.at;
}

}  // namespace litstream::ws
