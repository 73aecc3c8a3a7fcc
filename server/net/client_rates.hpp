// --patch-rate for the clients that a trusted proxy names: one token bucket per client address,
// shared by every connection, since a proxy spreads one student's requests over its pooled
// connections and carries many students' requests on each. Thread safe; at most kMaxClients
// buckets (a bucket that is full again is dropped first: it is the same as a new one).
#pragma once

#include <chrono>
#include <map>
#include <mutex>
#include <string>
#include <string_view>

#include "net/rate_limiter.hpp"

namespace litstream::net {

class ClientRates {
 public:
  static constexpr std::size_t kMaxClients = 65536;

  explicit ClientRates(double rate) : rate_(rate) {}  // rate <= 0: no limit

  // One change from `client`: zero when it may go ahead (a token is taken), else how long
  // until one may.
  std::chrono::milliseconds take(std::string_view client, RateLimiter::Clock::time_point now);

 private:
  const double rate_;
  std::mutex mutex_;  // guards buckets_
  std::map<std::string, RateLimiter, std::less<>> buckets_;
};

}  // namespace litstream::net
