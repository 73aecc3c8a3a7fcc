// The log rate limiter: the first of a repeated line is logged, repeats are counted into one
// summary per window, a quiet key is forgotten, keys are independent.
#include <gtest/gtest.h>

#include "stream/repeat_log_limiter.hpp"

namespace litstream::stream {
namespace {

using namespace std::chrono_literals;
using Clock = RepeatLogLimiter::Clock;

TEST(RepeatLogLimiter, LogsTheFirstAndCountsRepeatsIntoOneSummaryPerWindow) {
  RepeatLogLimiter limiter(10s);
  const auto t0 = Clock::now();
  int logged = 0;
  // 30 per second for 25 s: the frame loop of one failing room
  std::vector<RepeatLogLimiter::Summary> summaries;
  for (int i = 0; i < 30 * 25; ++i) {
    const auto now = t0 + std::chrono::milliseconds(i * 1000 / 30);
    // the render loop's order: due summaries first, then the frame
    for (auto& s : limiter.take_summaries(now)) summaries.push_back(s);
    if (limiter.should_log("room a: frame failed", now)) ++logged;
  }
  EXPECT_EQ(logged, 1);
  ASSERT_EQ(summaries.size(), 2u);  // at 10 s and 20 s
  EXPECT_EQ(summaries[0].key, "room a: frame failed");
  EXPECT_EQ(summaries[0].repeats, 299u);  // 300 frames in the first 10 s, one of them logged
  EXPECT_EQ(summaries[1].repeats, 300u);
  EXPECT_GE(summaries[0].over, 10s);
  EXPECT_LT(summaries[0].over, 10s + 50ms);
  // the last 5 s are summarised when their window ends
  const auto left = limiter.take_summaries(t0 + 30s);
  ASSERT_EQ(left.size(), 1u);
  EXPECT_GT(left[0].repeats, 140u);
  EXPECT_LT(left[0].repeats, 160u);
}

TEST(RepeatLogLimiter, AQuietKeyIsForgottenAndLoggedAgainNextTime) {
  RepeatLogLimiter limiter(10s);
  const auto t0 = Clock::now();
  EXPECT_TRUE(limiter.should_log("k", t0));
  EXPECT_FALSE(limiter.should_log("k", t0 + 1s));
  EXPECT_EQ(limiter.take_summaries(t0 + 10s).size(), 1u);  // one repeat: summarised
  EXPECT_FALSE(limiter.should_log("k", t0 + 12s));         // still counting (new window)
  EXPECT_EQ(limiter.take_summaries(t0 + 20s).size(), 1u);
  EXPECT_TRUE(limiter.take_summaries(t0 + 30s).empty());  // a whole window without repeats
  EXPECT_FALSE(limiter.next_due());                       // forgotten
  EXPECT_TRUE(limiter.should_log("k", t0 + 31s));         // logged again in full
}

TEST(RepeatLogLimiter, KeysAreIndependentAndNothingIsSummarisedEarly) {
  RepeatLogLimiter limiter(10s);
  const auto t0 = Clock::now();
  EXPECT_TRUE(limiter.should_log("a", t0));
  EXPECT_TRUE(limiter.should_log("b", t0 + 5s));
  EXPECT_FALSE(limiter.should_log("a", t0 + 6s));
  EXPECT_FALSE(limiter.should_log("b", t0 + 6s));
  EXPECT_EQ(limiter.next_due(), t0 + 10s);
  EXPECT_TRUE(limiter.take_summaries(t0 + 9s).empty());
  auto at10 = limiter.take_summaries(t0 + 10s);
  ASSERT_EQ(at10.size(), 1u);
  EXPECT_EQ(at10[0].key, "a");
  EXPECT_EQ(limiter.next_due(), t0 + 15s);
  auto at15 = limiter.take_summaries(t0 + 15s);
  ASSERT_EQ(at15.size(), 1u);
  EXPECT_EQ(at15[0].key, "b");
  EXPECT_EQ(at15[0].repeats, 1u);
}

}  // namespace
}  // namespace litstream::stream
