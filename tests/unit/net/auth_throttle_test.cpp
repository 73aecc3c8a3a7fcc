// The auth throttle against the guesser it exists for: a few wrong tokens are free, then each
// attempt waits twice as long as the one before (up to 10 minutes); a success resets; other
// addresses are untouched. The clock is simulated: an attacker who always waits exactly as
// long as told, and how far it gets.
#include <gtest/gtest.h>

#include "net/auth_throttle.hpp"

namespace litstream::net {
namespace {

using namespace std::chrono_literals;
using Clock = AuthThrottle::Clock;

// One wrong try from `address` at `now`, as the server makes it: asks first, and tells the
// outcome only when it was let through. False when it had to wait.
bool wrong_try(AuthThrottle& t, const std::string& address, Clock::time_point now) {
  if (t.wait(address, now).count() > 0) return false;
  t.failed(address, now);
  return true;
}

// Guesses as fast as the throttle lets it, from one address, for `budget` of simulated time.
// Returns how many tokens it could try (wrong ones: it never finds the right one).
long long guesses_within(AuthThrottle& t, Clock::duration budget, Clock::time_point start) {
  Clock::time_point now = start;
  long long tried = 0;
  while (now - start < budget) {
    const auto wait = t.wait("198.51.100.7", now);
    if (wait.count() > 0) {
      now += wait;  // sleeps exactly as long as Retry-After says
      continue;
    }
    t.failed("198.51.100.7", now);  // the reply to the try just let through
    ++tried;
    now += 10ms;  // one round trip
  }
  return tried;
}

TEST(AuthThrottle, AFewWrongTokensAreFreeThenEachTryWaitsTwiceAsLong) {
  AuthThrottle t;
  const auto t0 = Clock::now();
  for (int i = 0; i < AuthThrottle::kFreeFailures; ++i) {
    EXPECT_EQ(t.wait("a", t0).count(), 0) << i;
    EXPECT_FALSE(t.failed("a", t0));
  }
  EXPECT_EQ(t.wait("a", t0).count(), 0);
  EXPECT_TRUE(t.failed("a", t0)) << "the failure that starts the slow-down is reported once";
  EXPECT_EQ(t.wait("a", t0), 1000ms);
  EXPECT_EQ(t.wait("a", t0 + 400ms), 600ms);
  EXPECT_EQ(t.wait("a", t0 + 1s).count(), 0);
  EXPECT_FALSE(t.failed("a", t0 + 1s));
  EXPECT_EQ(t.wait("a", t0 + 1s), 2000ms);
  EXPECT_EQ(t.wait("a", t0 + 3s).count(), 0);
  EXPECT_FALSE(t.failed("a", t0 + 3s));
  EXPECT_EQ(t.wait("a", t0 + 3s), 4000ms);
}

TEST(AuthThrottle, ParallelTriesGetNoMoreThanOneAfterAnother) {
  AuthThrottle t;
  const auto t0 = Clock::now();
  int admitted = 0;
  for (int i = 0; i < 50; ++i) admitted += t.wait("a", t0).count() == 0;  // none answered yet
  EXPECT_EQ(admitted, AuthThrottle::kFreeFailures + 1);
  for (int i = 0; i < admitted; ++i) t.failed("a", t0);
  EXPECT_EQ(t.wait("a", t0), 1000ms);
}

TEST(AuthThrottle, TheWaitStopsGrowingAtTenMinutes) {
  AuthThrottle t;
  auto now = Clock::now();
  for (int i = 0; i < 40; ++i) {
    now += t.wait("a", now);
    ASSERT_TRUE(wrong_try(t, "a", now));
  }
  EXPECT_EQ(t.wait("a", now), std::chrono::milliseconds(AuthThrottle::kMaxDelay));
}

TEST(AuthThrottle, ASuccessResetsAndOtherAddressesAreNeverSlowed) {
  AuthThrottle t;
  const auto t0 = Clock::now();
  for (int i = 0; i < 12; ++i) wrong_try(t, "10.0.0.1", t0);
  EXPECT_GT(t.wait("10.0.0.1", t0).count(), 0);
  EXPECT_EQ(t.wait("10.0.0.2", t0).count(), 0) << "a classmate on another machine";
  EXPECT_EQ(t.wait("::1", t0).count(), 0);
  t.succeeded("10.0.0.1");
  for (int i = 0; i < AuthThrottle::kFreeFailures; ++i) EXPECT_TRUE(wrong_try(t, "10.0.0.1", t0));
  EXPECT_EQ(t.wait("10.0.0.1", t0).count(), 0) << "after a success the free ones are free again";
}

TEST(AuthThrottle, FailuresAreForgottenAfterAQuietHour) {
  AuthThrottle t;
  const auto t0 = Clock::now();
  for (int i = 0; i < AuthThrottle::kFreeFailures; ++i) wrong_try(t, "a", t0);
  const auto later = t0 + AuthThrottle::kForgetAfter + 1s;
  for (int i = 0; i < AuthThrottle::kFreeFailures; ++i)
    EXPECT_TRUE(wrong_try(t, "a", later)) << "counted from one again";
}

TEST(AuthThrottle, AFourDigitTokenCannotBeFoundInAMinuteNorAllTenThousandTriedInADay) {
  AuthThrottle t;
  const auto t0 = Clock::now();
  const long long in_a_minute = guesses_within(t, 60s, t0);
  EXPECT_LE(in_a_minute, AuthThrottle::kFreeFailures + 7) << "5 free, then 1+2+4+8+16+32 s";
  AuthThrottle fresh;
  const long long in_a_day = guesses_within(fresh, 24h, t0);
  EXPECT_LT(in_a_day, 10000) << "all 4-digit tokens would take more than a day";
  EXPECT_LT(in_a_day, 200);
}

TEST(AuthThrottle, ManyAddressesStayWithinTheMemoryBoundAndGuessersAreKept) {
  AuthThrottle t;
  const auto t0 = Clock::now();
  for (int i = 0; i < 12; ++i) wrong_try(t, "guesser", t0);
  for (std::size_t i = 0; i < AuthThrottle::kMaxAddresses + 10; ++i)
    wrong_try(t, "10." + std::to_string(i), t0);
  EXPECT_GT(t.wait("guesser", t0).count(), 0) << "one still waiting is never dropped";
}

}  // namespace
}  // namespace litstream::net
