// A viewer's link in numbers (stream/link_meter.hpp) and the room's worst link as the
// teacher's tile shows it (stream/link_summary.hpp).
#include <gtest/gtest.h>

#include "stream/link_meter.hpp"
#include "stream/link_summary.hpp"

namespace litstream::stream {
namespace {

using namespace std::chrono_literals;

TEST(LinkMeter, RatesOverTheLastWholeSecond) {
  const auto t0 = LinkMeter::Clock::time_point{} + 100s;
  LinkMeter meter(t0);
  EXPECT_EQ(meter.rates(t0 + 500ms).fps, 0.0) << "no whole second yet";
  for (int i = 0; i < 30; ++i) meter.sent(1000, t0 + i * 33ms);
  const auto r = meter.rates(t0 + 1s);
  EXPECT_DOUBLE_EQ(r.fps, 30.0);
  EXPECT_DOUBLE_EQ(r.bytes_per_second, 30000.0);
  EXPECT_EQ(r.frames, 30u);
  // Nothing sent for 3 s: the next read ends a window of 3 s with nothing in it.
  EXPECT_EQ(meter.rates(t0 + 4s).fps, 0.0);
  EXPECT_EQ(meter.rates(t0 + 4s).frames, 30u);
  meter.dropped();
  const ViewerReport report = meter.report(ViewerKind::Mjpeg, t0 + 4s);
  EXPECT_EQ(report.kind, ViewerKind::Mjpeg);
  EXPECT_EQ(report.frames_sent, 30u);
  EXPECT_EQ(report.dropped, 1u);
  EXPECT_DOUBLE_EQ(report.connected_seconds, 4.0);
  EXPECT_FALSE(report.rtt_seconds);
}

ViewerReport viewer(double fps, std::optional<double> rtt) {
  ViewerReport v;
  v.fps = fps;
  v.rtt_seconds = rtt;
  return v;
}

TEST(LinkSummary, TheWorstViewerAndHowManyFallBehind) {
  EXPECT_FALSE(summarize_links({}, 30.0));
  const auto s =
      summarize_links({viewer(29.5, 0.003), viewer(6.0, 0.180), viewer(30.0, std::nullopt)}, 30.0);
  ASSERT_TRUE(s);
  EXPECT_EQ(s->viewers, 3u);
  EXPECT_EQ(s->behind, 1u);
  EXPECT_EQ(s->fps, 6.0);
  EXPECT_EQ(s->rtt_seconds, 0.180);
}

TEST(LinkSummary, ALongRoundTripIsBehindEvenAtFullRate) {
  const auto s = summarize_links({viewer(30.0, 0.002), viewer(30.0, 0.400)}, 30.0);
  ASSERT_TRUE(s);
  EXPECT_EQ(s->behind, 1u);
  EXPECT_EQ(s->rtt_seconds, 0.400);
}

TEST(LinkSummary, AStillRoomPutsNobodyBehind) {
  // A paused room sends about one frame a second: a window with none is no bad link.
  const auto s = summarize_links({viewer(0.0, 0.001), viewer(1.0, 0.002)}, 1.0);
  ASSERT_TRUE(s);
  EXPECT_EQ(s->behind, 0u);
  EXPECT_EQ(s->fps, 0.0) << "the slowest is still named";
}

}  // namespace
}  // namespace litstream::stream
