// The per-connection token bucket: a burst, then the average rate, and when to retry.
#include "net/rate_limiter.hpp"

#include <gtest/gtest.h>

namespace litstream::net {
namespace {

using namespace std::chrono_literals;

TEST(RateLimiter, BurstThenRate) {
  RateLimiter limiter(10.0, 10.0);
  const auto t0 = RateLimiter::Clock::now();
  for (int i = 0; i < 10; ++i) EXPECT_TRUE(limiter.try_take(t0)) << i;
  EXPECT_FALSE(limiter.try_take(t0));
  EXPECT_EQ(limiter.retry_after(t0), 101ms);  // one token at 10 a second, rounded up
  EXPECT_FALSE(limiter.try_take(t0 + 50ms));
  EXPECT_TRUE(limiter.try_take(t0 + 100ms));
  EXPECT_FALSE(limiter.try_take(t0 + 100ms));
  // A quiet second refills the burst, not more.
  for (int i = 0; i < 10; ++i) EXPECT_TRUE(limiter.try_take(t0 + 5s)) << i;
  EXPECT_FALSE(limiter.try_take(t0 + 5s));
}

TEST(RateLimiter, SustainedRateIsTheLimit) {
  RateLimiter limiter(20.0, 20.0);
  const auto t0 = RateLimiter::Clock::now();
  int taken = 0;
  for (int ms = 0; ms < 10000; ++ms)  // a client trying 1000 times a second for 10 s
    taken += limiter.try_take(t0 + std::chrono::milliseconds(ms)) ? 1 : 0;
  EXPECT_GE(taken, 20 + 199);  // the burst, then 20 a second
  EXPECT_LE(taken, 20 + 200);
}

TEST(RateLimiter, ZeroRateIsNoLimit) {
  RateLimiter limiter(0.0, 0.0);
  EXPECT_FALSE(limiter.limited());
  const auto t0 = RateLimiter::Clock::now();
  for (int i = 0; i < 100000; ++i) ASSERT_TRUE(limiter.try_take(t0));
  EXPECT_EQ(limiter.retry_after(t0), 0ms);
}

TEST(RateLimiter, ClockGoingBackwardsGivesNothingAway) {
  RateLimiter limiter(1.0, 1.0);
  const auto t0 = RateLimiter::Clock::now();
  EXPECT_TRUE(limiter.try_take(t0 + 10s));
  EXPECT_FALSE(limiter.try_take(t0));  // earlier than the last call
  EXPECT_FALSE(limiter.try_take(t0 + 10s));
  EXPECT_TRUE(limiter.try_take(t0 + 11s));
}

}  // namespace
}  // namespace litstream::net
