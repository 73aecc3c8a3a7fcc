#include "net/auth_throttle.hpp"

#include <algorithm>

namespace litstream::net {

namespace {

// The wait after the n-th failure beyond the free ones (n >= 1): kFirstDelay * 2^(n-1).
AuthThrottle::Clock::duration delay_after(int n) {
  auto d = std::chrono::duration_cast<AuthThrottle::Clock::duration>(AuthThrottle::kFirstDelay);
  for (int i = 1; i < n && d < AuthThrottle::kMaxDelay; ++i) d *= 2;
  return std::min<AuthThrottle::Clock::duration>(d, AuthThrottle::kMaxDelay);
}

}  // namespace

std::chrono::milliseconds AuthThrottle::wait(std::string_view address, Clock::time_point now) {
  std::lock_guard lock(mutex_);
  auto it = entries_.find(address);
  if (it == entries_.end()) {
    if (entries_.size() >= kMaxAddresses) forget_old_locked(now);
    it = entries_.emplace(std::string(address), Entry{}).first;
  } else if (it->second.under_way == 0 && now - it->second.last_failure > kForgetAfter &&
             now >= it->second.next_try) {
    it->second = Entry{};
  }
  Entry& e = it->second;
  // Rounded up: a client that waits exactly this long may try.
  if (now < e.next_try) return std::chrono::ceil<std::chrono::milliseconds>(e.next_try - now);
  const int tries = e.failures + e.under_way;  // were they all wrong, this one is tries + 1
  if (tries >= kFreeFailures) e.next_try = now + delay_after(tries + 1 - kFreeFailures);
  ++e.under_way;
  return std::chrono::milliseconds(0);
}

bool AuthThrottle::failed(std::string_view address, Clock::time_point now) {
  std::lock_guard lock(mutex_);
  auto it = entries_.find(address);
  if (it == entries_.end()) {
    if (entries_.size() >= kMaxAddresses) forget_old_locked(now);
    it = entries_.emplace(std::string(address), Entry{}).first;
  }
  Entry& e = it->second;
  if (e.under_way > 0) --e.under_way;
  ++e.failures;
  e.last_failure = now;
  if (e.failures <= kFreeFailures) return false;
  e.next_try = std::max(e.next_try, now + delay_after(e.failures - kFreeFailures));
  return e.failures == kFreeFailures + 1;
}

void AuthThrottle::succeeded(std::string_view address) {
  std::lock_guard lock(mutex_);
  if (const auto it = entries_.find(address); it != entries_.end()) entries_.erase(it);
}

// Drops the addresses that are not slowed down now and failed long ago; when that is not
// enough, every address that may try now (those still waiting are kept: they are the guessers).
void AuthThrottle::forget_old_locked(Clock::time_point now) {
  std::erase_if(entries_, [now](const auto& kv) {
    return kv.second.under_way == 0 && now >= kv.second.next_try &&
           now - kv.second.last_failure > kForgetAfter;
  });
  if (entries_.size() < kMaxAddresses) return;
  std::erase_if(entries_, [now](const auto& kv) {
    return kv.second.under_way == 0 && now >= kv.second.next_try;
  });
}

}  // namespace litstream::net
