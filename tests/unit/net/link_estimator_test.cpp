// The per-viewer tier estimator on a simulated link (no sockets, its own clock): a link that
// cannot carry the full tier steps down within 2 s and stays, a fast one never moves (nor for
// a stall of a moment, while one that lasts is a slow link), a link
// that gets faster is followed back up, a try up that fails waits longer before the next, and
// the client's cap bounds the tier and paces the frames.
#include "net/link_estimator.hpp"

#include <gtest/gtest.h>

#include <optional>

namespace litstream::net {
namespace {

using namespace std::chrono_literals;
using stream::Tier;
using Clock = LinkEstimator::Clock;

// Bytes of a frame per tier at 640x480: full, lighter (q50), small (half size, q70).
constexpr std::array<std::size_t, stream::kTierCount> kBytes{33000, 18000, 9400};

// A room at 30 fps offering every tier; one frame on the wire at a time at `bytes_per_second`,
// one pending (latest wins), as a viewer's outbox and socket are.
class SimulatedLink {
 public:
  explicit SimulatedLink(double bytes_per_second) : rate_(bytes_per_second) {}
  void set_rate(double bytes_per_second) { rate_ = bytes_per_second; }

  // Runs `seconds` of frames; the tier of each frame sent goes to `tiers_sent`.
  void run(LinkEstimator& e, std::chrono::milliseconds how_long) {
    const auto end = now_ + how_long;
    for (; now_ < end; now_ += 33333us) {
      finish_until(e, now_);
      const bool superseded = pending_.has_value();
      pending_ = e.tier();
      e.offered(superseded, kBytes, now_);
      start_if_free(e);
    }
  }
  Clock::time_point now() const { return now_; }
  // Every write from now waits `how_long` in the socket: a reader that does not get the CPU
  // for a moment, on a link that is fast again after it.
  void stall(std::chrono::milliseconds how_long) { free_at_ = std::max(free_at_, now_ + how_long); }
  int sent_small = 0, sent_other = 0;

 private:
  void finish_until(LinkEstimator& e, Clock::time_point t) {
    while (in_flight_ && free_at_ <= t) {
      e.sent(in_flight_bytes_, free_at_);
      in_flight_ = false;
      start_if_free(e, free_at_);
    }
  }
  void start_if_free(LinkEstimator& e, std::optional<Clock::time_point> at = std::nullopt) {
    if (in_flight_ || !pending_) return;
    const Tier t = *pending_;
    pending_.reset();
    (t == Tier::Small ? sent_small : sent_other)++;
    in_flight_bytes_ = kBytes[static_cast<std::size_t>(t)];
    const auto begun = at.value_or(now_) + e.cap_wait(at.value_or(now_));
    e.writing(begun);
    const auto start = std::max(begun, free_at_);
    free_at_ = start + std::chrono::duration_cast<Clock::duration>(
                           std::chrono::duration<double>(in_flight_bytes_ / rate_));
    in_flight_ = true;
  }

  double rate_;
  Clock::time_point now_ = Clock::time_point{} + 1h;
  Clock::time_point free_at_ = now_;
  std::optional<Tier> pending_;
  bool in_flight_ = false;
  std::size_t in_flight_bytes_ = 0;
};

TEST(LinkEstimator, ASlowLinkStepsDownWithinTwoSecondsAndStays) {
  SimulatedLink link(250e3);  // 2 Mbit/s: the full tier needs 1 MB/s, the small one 282 kB/s
  LinkEstimator e(link.now());
  link.run(e, 2s);
  EXPECT_EQ(e.tier(), Tier::Small);
  const auto changes = e.changes();
  link.run(e, 8s);  // steady: no try up before the figure it carried is 10 s old
  EXPECT_EQ(e.tier(), Tier::Small);
  EXPECT_EQ(e.changes(), changes);
  EXPECT_EQ(e.still_tier(), Tier::Full) << "250 kB/s carries a full still in half a second";
}

TEST(LinkEstimator, AFastLinkNeverMoves) {
  SimulatedLink link(5e6);
  LinkEstimator e(link.now());
  link.run(e, 10s);
  EXPECT_EQ(e.tier(), Tier::Full);
  EXPECT_EQ(e.changes(), 0u);
  EXPECT_EQ(link.sent_small, 0);
}

TEST(LinkEstimator, AStallOfAFastLinkDoesNotMoveIt) {
  SimulatedLink link(5e6);
  LinkEstimator e(link.now());
  link.run(e, 2s);
  // Each from a window's start, or from its middle, so across two windows.
  for (const auto offset : {0ms, 250ms}) {
    for (const auto stall : {300ms, 450ms, 700ms}) {
      link.run(e, offset);
      link.stall(stall);
      link.run(e, 3s);
    }
  }
  EXPECT_EQ(e.tier(), Tier::Full);
  EXPECT_EQ(e.changes(), 0u);
  EXPECT_EQ(link.sent_small, 0);
}

TEST(LinkEstimator, AStallThatLastsIsALink) {
  SimulatedLink link(5e6);
  LinkEstimator e(link.now());
  link.run(e, 2s);
  for (int i = 0; i < 20; ++i) {  // 2 s of a reader that takes a frame every 100 ms
    link.stall(100ms);
    link.run(e, 100ms);
  }
  EXPECT_NE(e.tier(), Tier::Full);
}

TEST(LinkEstimator, TriesUpAtMostOnceInTenSecondsAndBacksOffWhenItFails) {
  SimulatedLink link(250e3);
  LinkEstimator e(link.now());
  link.run(e, 30s);
  // Down once; then tries 10 s and 20 s later that fail (each an up and a down again).
  EXPECT_LE(e.changes(), 5u);
  EXPECT_EQ(e.tier(), Tier::Small);
}

TEST(LinkEstimator, FollowsALinkThatGetsFasterBackUp) {
  SimulatedLink link(250e3);
  LinkEstimator e(link.now());
  link.run(e, 3s);
  ASSERT_EQ(e.tier(), Tier::Small);
  link.set_rate(5e6);
  link.run(e, 16s);  // the figure of the slow link expires after 10 s, then one tier per 2 s
  EXPECT_EQ(e.tier(), Tier::Full);
}

TEST(LinkEstimator, TheCapBoundsTheTierAndPacesTheFrames) {
  SimulatedLink link(5e6);
  LinkEstimator e(link.now());
  e.set_cap(500e3 / 8, link.now());  // 500 kbit/s
  link.run(e, 3s);
  EXPECT_EQ(e.tier(), Tier::Small);
  e.sent(9400, link.now());
  EXPECT_GT(e.cap_wait(link.now()), 100ms) << "9.4 kB at 62.5 kB/s take 150 ms";
  EXPECT_EQ(e.cap_wait(link.now() + 1s), Clock::duration::zero());
  e.set_cap(64e3 / 8, link.now());
  EXPECT_EQ(e.still_tier(), Tier::Small) << "8 kB/s cannot carry a full still";
  e.set_cap(std::nullopt, link.now());
  EXPECT_EQ(e.cap_wait(link.now()), Clock::duration::zero());
}

}  // namespace
}  // namespace litstream::net
