#include "net/client_rates.hpp"

#include <algorithm>
#include <iterator>

namespace litstream::net {

std::chrono::milliseconds ClientRates::take(std::string_view client,
                                            RateLimiter::Clock::time_point now) {
  if (rate_ <= 0.0) return std::chrono::milliseconds(0);
  std::lock_guard lock(mutex_);
  auto it = buckets_.find(client);
  if (it == buckets_.end()) {
    if (buckets_.size() >= kMaxClients) {
      for (auto b = buckets_.begin(); b != buckets_.end();)
        b = b->second.idle(now) ? buckets_.erase(b) : std::next(b);
      // All of them busy at once: start everyone anew rather than grow without bound.
      if (buckets_.size() >= kMaxClients) buckets_.clear();
    }
    it = buckets_.emplace(std::string(client), RateLimiter(rate_, rate_)).first;
  }
  if (it->second.try_take(now)) return std::chrono::milliseconds(0);
  return std::max(std::chrono::milliseconds(1), it->second.retry_after(now));
}

}  // namespace litstream::net
