// The renderer's failure state machine: which failures are the renderer's, probing, rebuilds
// with backoff, giving up after the bound, and what /healthz is told.
#include <gtest/gtest.h>

#include "stream/render_recovery.hpp"

namespace litstream::stream {
namespace {

using namespace std::chrono_literals;
using Clock = RenderRecovery::Clock;
using Action = RenderRecovery::Action;
using State = RenderRecovery::State;

TEST(RenderRecovery, InputFailuresNeverTouchTheRenderer) {
  RenderRecovery r;
  const auto t0 = Clock::now();
  for (int i = 0; i < 1000; ++i)
    EXPECT_EQ(r.frame_failed(FrameFailure::Input, t0 + i * 33ms), Action::None);
  EXPECT_EQ(r.state(), State::Ok);
  EXPECT_FALSE(r.failing_since());
  EXPECT_FALSE(r.unhealthy(t0 + 60s));
}

TEST(RenderRecovery, KUnexplainedFailuresInARowAskForAProbe) {
  RecoveryLimits limits;
  limits.unexplained_before_probe = 3;
  RenderRecovery r(limits);
  const auto t0 = Clock::now();
  EXPECT_EQ(r.frame_failed(FrameFailure::Unexplained, t0), Action::None);
  EXPECT_EQ(r.state(), State::Failing);
  EXPECT_EQ(r.failing_since(), t0);
  EXPECT_EQ(r.frame_failed(FrameFailure::Unexplained, t0 + 1ms), Action::None);
  // a good frame in between: the renderer works, the count starts again
  r.frame_ok();
  EXPECT_EQ(r.state(), State::Ok);
  EXPECT_FALSE(r.failing_since());
  EXPECT_EQ(r.frame_failed(FrameFailure::Unexplained, t0 + 2ms), Action::None);
  EXPECT_EQ(r.frame_failed(FrameFailure::Input, t0 + 3ms), Action::None);  // not counted
  EXPECT_EQ(r.frame_failed(FrameFailure::Unexplained, t0 + 4ms), Action::None);
  EXPECT_EQ(r.frame_failed(FrameFailure::Unexplained, t0 + 5ms), Action::Probe);
  EXPECT_EQ(r.failing_since(), t0 + 2ms);
}

TEST(RenderRecovery, AProbeThatRendersBlamesTheFramesNotTheRenderer) {
  RenderRecovery r;
  const auto t0 = Clock::now();
  for (int i = 0; i < 2; ++i) r.frame_failed(FrameFailure::Unexplained, t0);
  ASSERT_EQ(r.frame_failed(FrameFailure::Unexplained, t0), Action::Probe);
  EXPECT_EQ(r.probe_done(true, t0 + 1ms), Action::None);
  EXPECT_EQ(r.state(), State::Ok);
  EXPECT_FALSE(r.unhealthy(t0 + 60s));
  EXPECT_EQ(r.attempts(), 0);
}

TEST(RenderRecovery, AFailedProbeRebuildsAtOnceThenBacksOffDoubling) {
  RecoveryLimits limits;
  limits.first_backoff = 100ms;
  limits.max_backoff = 1000ms;
  RenderRecovery r(limits);
  const auto t0 = Clock::now();
  for (int i = 0; i < 2; ++i) r.frame_failed(FrameFailure::Unexplained, t0);
  ASSERT_EQ(r.frame_failed(FrameFailure::Unexplained, t0), Action::Probe);
  EXPECT_EQ(r.probe_done(false, t0), Action::Recreate);
  EXPECT_EQ(r.state(), State::Lost);
  EXPECT_EQ(r.next_attempt(), t0);  // the first rebuild at once
  auto now = t0;
  std::vector<Clock::duration> waits;
  for (int i = 0; i < 6; ++i) {
    ASSERT_EQ(r.recreate_failed(now), Action::None);
    waits.push_back(r.next_attempt() - now);
    now = r.next_attempt();
  }
  EXPECT_EQ(waits, (std::vector<Clock::duration>{100ms, 200ms, 400ms, 800ms, 1000ms, 1000ms}));
  EXPECT_EQ(r.attempts(), 6);
  // frames while lost are not drawn: nothing they say changes the plan
  EXPECT_EQ(r.frame_failed(FrameFailure::ContextLost, now), Action::None);
  r.recreated();
  EXPECT_EQ(r.state(), State::Failing);  // rebuilt, not yet proven by a frame
  r.frame_ok();
  EXPECT_EQ(r.state(), State::Ok);
  EXPECT_EQ(r.attempts(), 0);
}

TEST(RenderRecovery, AContextLossRebuildsWithoutProbing) {
  RenderRecovery r;
  const auto t0 = Clock::now();
  EXPECT_EQ(r.frame_failed(FrameFailure::ContextLost, t0), Action::Recreate);
  EXPECT_EQ(r.state(), State::Lost);
  r.recreated();
  EXPECT_EQ(r.probe_done(true, t0 + 200ms), Action::None);
  EXPECT_EQ(r.state(), State::Ok);
}

TEST(RenderRecovery, GivesUpOnceRebuildsFailForTheBound) {
  RecoveryLimits limits;
  limits.give_up_after = 30s;
  RenderRecovery r(limits);
  const auto t0 = Clock::now();
  ASSERT_EQ(r.frame_failed(FrameFailure::ContextLost, t0), Action::Recreate);
  auto now = t0;
  Action last = Action::None;
  int tries = 0;
  while (last != Action::GiveUp && tries < 1000) {
    now = r.next_attempt();
    last = r.recreate_failed(now);
    ++tries;
  }
  ASSERT_EQ(last, Action::GiveUp);
  EXPECT_GE(now - t0, 30s);
  EXPECT_LT(now - t0, 30s + limits.max_backoff);  // not a whole backoff late
  EXPECT_EQ(r.state(), State::GaveUp);
  EXPECT_TRUE(r.unhealthy(now));
  r.frame_ok();  // nothing brings it back
  EXPECT_EQ(r.state(), State::GaveUp);
}

TEST(RenderRecovery, RebuildsThatSucceedButDoNotHelpAlsoEndAtTheBound) {
  RenderRecovery r;
  const auto t0 = Clock::now();
  auto now = t0;
  Action a = r.frame_failed(FrameFailure::ContextLost, now);
  int rebuilds = 0;
  while (a == Action::Recreate && rebuilds < 1000) {
    now = std::max(now, r.next_attempt());
    r.recreated();  // the new renderer loses its context again at once
    ++rebuilds;
    now += 10ms;
    a = r.frame_failed(FrameFailure::ContextLost, now);
  }
  EXPECT_EQ(a, Action::GiveUp);
  EXPECT_GE(now - t0, kRendererGiveUpAfter);
  EXPECT_GT(rebuilds, 10);
}

TEST(RenderRecovery, UnhealthyOnlyAfterFailingForAWhile) {
  RecoveryLimits limits;
  limits.unhealthy_after = 5s;
  RenderRecovery r(limits);
  const auto t0 = Clock::now();
  r.frame_failed(FrameFailure::Unexplained, t0);
  EXPECT_FALSE(r.unhealthy(t0 + 4s));
  EXPECT_TRUE(r.unhealthy(t0 + 5s));
  r.frame_ok();
  EXPECT_FALSE(r.unhealthy(t0 + 6s));
  EXPECT_STREQ(state_name(r.state()), "ok");
}

}  // namespace
}  // namespace litstream::stream
