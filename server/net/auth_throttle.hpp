// Makes guessing tokens useless: failed authentications (a wrong room or admin token, REST or
// WebSocket) are counted per client address. The first few are free; after them each further
// attempt from that address must wait twice as long as the one before, up to kMaxDelay, and
// is refused (429 with Retry-After) without its token being looked at. A success resets the
// address; other addresses are never affected. Thread safe.
#pragma once

#include <chrono>
#include <map>
#include <mutex>
#include <string>
#include <string_view>

namespace litstream::net {

class AuthThrottle {
 public:
  using Clock = std::chrono::steady_clock;

  static constexpr int kFreeFailures = 5;                       // a typo or two costs nothing
  static constexpr std::chrono::seconds kFirstDelay{1};         // then 1 s, 2 s, 4 s, ...
  static constexpr std::chrono::seconds kMaxDelay{10 * 60};     // ... up to 10 minutes
  static constexpr std::chrono::seconds kForgetAfter{60 * 60};  // an hour without failures
  static constexpr std::size_t kMaxAddresses = 65536;           // memory bound

  // Zero: the address may try now, and the attempt is counted as under way (its outcome must
  // follow: failed() or succeeded()); beyond the free ones it pushes the next try back at
  // once, so that parallel connections get no more tries than one. Otherwise how long the
  // address must still wait (the attempt is refused unread).
  std::chrono::milliseconds wait(std::string_view address, Clock::time_point now = Clock::now());
  // A wrong token from `address`. True when this failure starts the slow-down (log it once).
  bool failed(std::string_view address, Clock::time_point now = Clock::now());
  void succeeded(std::string_view address);

 private:
  struct Entry {
    int failures = 0;
    int under_way = 0;  // admitted attempts whose outcome is not known yet
    Clock::time_point last_failure{};
    Clock::time_point next_try{};  // no attempt before this
  };
  void forget_old_locked(Clock::time_point now);

  mutable std::mutex mutex_;
  std::map<std::string, Entry, std::less<>> entries_;
};

}  // namespace litstream::net
