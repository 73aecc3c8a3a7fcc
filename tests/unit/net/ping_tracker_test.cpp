// The viewer heartbeat's rules (ws/ping_tracker.hpp): a ping a tick, the round trip of the
// pong that answers one, and the close after 3 missed pongs in a row.
#include "ws/ping_tracker.hpp"

#include <gtest/gtest.h>

namespace litstream::ws {
namespace {

using namespace std::chrono_literals;
using Action = PingTracker::Action;

TEST(PingTracker, PingsAtOnceAndMeasuresTheRoundTrip) {
  PingTracker p;
  const auto t0 = PingTracker::Clock::time_point{} + 100s;
  const auto first = p.tick(t0);
  ASSERT_EQ(first.action, Action::Ping);
  p.ping_written();
  const auto rtt = p.pong(first.payload, t0 + 180ms);
  ASSERT_TRUE(rtt);
  EXPECT_EQ(*rtt, 180ms);
  EXPECT_FALSE(p.pong(first.payload, t0 + 200ms)) << "a second pong answers nothing";
  EXPECT_EQ(p.tick(t0 + 2s).action, Action::Ping);
  EXPECT_EQ(p.missed(), 0);
}

TEST(PingTracker, ClosesAfterThreeMissedPongs) {
  PingTracker p;
  auto t = PingTracker::Clock::time_point{} + 100s;
  int pings = 0;
  for (int tick = 0; tick < 10; ++tick, t += PingTracker::kInterval) {
    const auto next = p.tick(t);
    if (next.action == Action::Close) {
      EXPECT_EQ(tick, 3) << "ping at 0, 2 and 4 s unanswered: closed at 6 s";
      EXPECT_EQ(pings, 3);
      return;
    }
    ASSERT_EQ(next.action, Action::Ping);
    ++pings;
    p.ping_written();
  }
  FAIL() << "never closed";
}

TEST(PingTracker, AStalledPingCountsAsMissedAndNoSecondOneStarts) {
  PingTracker p;
  auto t = PingTracker::Clock::time_point{} + 100s;
  EXPECT_EQ(p.tick(t).action, Action::Ping);  // its write never ends: the socket is stalled
  EXPECT_EQ(p.tick(t += 2s).action, Action::Wait);
  EXPECT_EQ(p.tick(t += 2s).action, Action::Wait);
  EXPECT_EQ(p.tick(t += 2s).action, Action::Close);
}

TEST(PingTracker, ALatePongOfAnEarlierPingStillCounts) {
  PingTracker p;
  auto t = PingTracker::Clock::time_point{} + 100s;
  const auto first = p.tick(t);
  p.ping_written();
  EXPECT_EQ(p.tick(t + 2s).action, Action::Ping);  // the first is missed for now
  p.ping_written();
  EXPECT_EQ(p.missed(), 1);
  const auto rtt = p.pong(first.payload, t + 3s);
  ASSERT_TRUE(rtt);
  EXPECT_EQ(*rtt, 3s) << "a slow link's round trip, longer than the interval";
  EXPECT_EQ(p.missed(), 0);
}

TEST(PingTracker, PongsThatAnswerNoPingAreIgnored) {
  PingTracker p;
  const auto t = PingTracker::Clock::time_point{} + 100s;
  p.tick(t);
  p.ping_written();
  for (const char* junk : {"", "0", "2", "1x", "-1", "99999999999999999999999", "abc"})
    EXPECT_FALSE(p.pong(junk, t + 1s)) << junk;
  EXPECT_EQ(p.tick(t + 2s).action, Action::Ping);
  EXPECT_EQ(p.missed(), 1);
}

}  // namespace
}  // namespace litstream::ws
