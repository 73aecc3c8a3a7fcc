// Rooms without a renderer: animation clock, versioned atomic updates, the render schedule
// (fps cap, render at once on change, nothing while paused or unwatched), fan-out, names.
#include <gtest/gtest.h>

#include <condition_variable>
#include <mutex>
#include <thread>

#include "params/param_json.hpp"
#include "stream/metrics.hpp"
#include "stream/room.hpp"
#include "stream/room_registry.hpp"

namespace litstream::stream {
namespace {

using namespace std::chrono_literals;
using Clock = std::chrono::steady_clock;

TEST(AnimationClock, AdvancesOnlyWhilePlayingScaledBySpeed) {
  const auto t0 = Clock::now();
  AnimationClock c(t0);
  EXPECT_NEAR(c.time(t0 + 2s), 2.0, 1e-9);
  c.set(false, 1.0, t0 + 2s);  // pause at 2 s
  EXPECT_NEAR(c.time(t0 + 10s), 2.0, 1e-9);
  c.set(true, 0.5, t0 + 10s);  // resume at half speed: continuous
  EXPECT_NEAR(c.time(t0 + 10s), 2.0, 1e-9);
  EXPECT_NEAR(c.time(t0 + 14s), 4.0, 1e-9);
}

struct Recorder : Subscriber {
  std::vector<FramePtr> frames;
  std::vector<ParamsStatePtr> params;
  void on_frame(FramePtr f) override { frames.push_back(std::move(f)); }
  void on_params(ParamsStatePtr s) override { params.push_back(std::move(s)); }
};

FramePtr frame(std::uint64_t seq, std::uint64_t version) {
  auto f = std::make_shared<Frame>();
  f->seq = seq;
  f->version = version;
  return f;
}

class RoomTest : public ::testing::Test {
 protected:
  params::ParamTable table;
  Metrics metrics;
  int wakes = 0;
  Room room{"r", table, metrics, [this] { ++wakes; }};
};

TEST_F(RoomTest, UpdatesAreVersionedAtomicAndBroadcast) {
  auto viewer = std::make_shared<Recorder>();
  room.subscribe(viewer);
  ASSERT_EQ(viewer->params.size(), 1u);
  EXPECT_EQ(viewer->params[0]->version, 1u);
  const auto next = room.update([&](const params::Params& p) {
    return params::apply_merge_patch(table, p,
                                     nlohmann::json::parse(R"({"material":{"shininess":8}})"));
  });
  EXPECT_EQ(next->version, 2u);
  ASSERT_EQ(viewer->params.size(), 2u);
  EXPECT_EQ(viewer->params[1]->params.material.shininess, 8.0);
  EXPECT_THROW(room.update([&](const params::Params& p) {
    return params::apply_merge_patch(
        table, p, nlohmann::json::parse(R"({"material":{"shininess":8},"light":{"ambient":3}})"));
  }),
               params::ParamError);
  EXPECT_EQ(room.state()->version, 2u);
  EXPECT_EQ(viewer->params.size(), 2u);
  EXPECT_GE(wakes, 2);
}

TEST_F(RoomTest, TheWatchdogFallsBackAfterThreeFarTooSlowFramesInARow) {
  struct Told : Recorder {
    std::vector<ShaderStatePtr> shaders;
    void on_shader(ShaderStatePtr s) override { shaders.push_back(std::move(s)); }
  };
  auto viewer = std::make_shared<Told>();
  room.subscribe(viewer);
  const double budget = 1.0 / 30;  // 33 ms; "far too long": over 133 ms
  EXPECT_FALSE(room.shader_frame(1, 1.0, budget)) << "the lecture's shader is not watched";
  const auto own = room.set_shader({std::string("own"), std::nullopt});
  ASSERT_EQ(own->version, 2u);
  EXPECT_FALSE(room.shader_frame(2, 0.2, budget));
  EXPECT_FALSE(room.shader_frame(2, 0.2, budget));
  EXPECT_FALSE(room.shader_frame(2, 0.1, budget)) << "a frame in budget ends the run";
  EXPECT_FALSE(room.shader_frame(1, 0.5, budget)) << "a frame of another version";
  EXPECT_FALSE(room.shader_frame(2, 0.3, budget));
  EXPECT_FALSE(room.shader_frame(2, 0.2, budget));
  const auto back = room.shader_frame(2, 0.25, budget);
  ASSERT_TRUE(back);
  EXPECT_EQ(back->version, 3u);
  EXPECT_FALSE(back->sources.own());
  EXPECT_NE(back->fallback.find("3 frames in a row take 200 ms or more"), std::string::npos)
      << back->fallback;
  EXPECT_EQ(room.shader(), back);
  ASSERT_EQ(viewer->shaders.size(), 2u);
  EXPECT_EQ(viewer->shaders[1], back) << "the viewers are told";
  EXPECT_FALSE(room.shader_frame(2, 1.0, budget)) << "once";
}

TEST_F(RoomTest, NothingIsDueWithoutViewers) {
  EXPECT_FALSE(room.next_due(Clock::now()));
  EXPECT_FALSE(room.begin_render(Clock::now()));
}

TEST_F(RoomTest, ScheduleRespectsFpsAndRendersAtOnceOnChange) {
  auto viewer = std::make_shared<Recorder>();
  room.subscribe(viewer);
  const auto t0 = Clock::now();
  ASSERT_TRUE(room.begin_render(t0));  // a new viewer: due now
  // playing at 30 fps: the next frame is due one period later
  auto due = room.next_due(t0);
  ASSERT_TRUE(due);
  EXPECT_NEAR(std::chrono::duration<double>(*due - t0).count(), 1.0 / 30, 1e-3);
  EXPECT_FALSE(room.begin_render(t0 + 10ms));
  // a change is due at once
  room.update([](const params::Params& p) { return p; });
  const auto now = Clock::now();
  due = room.next_due(now);
  ASSERT_TRUE(due);
  EXPECT_LE(*due, now);
  const auto job = room.begin_render(now);
  ASSERT_TRUE(job);
  EXPECT_EQ(job->state->version, 2u);
  // a burst of changes cannot exceed fps for long: at most ~fps + burst frames in a second.
  // The second is simulated from a start ahead of the real clock, which update() reads: on a
  // slow machine the loop may take longer than the second it simulates.
  const auto burst_start = Clock::now() + 10s;
  int frames = 0;
  for (int ms = 0; ms < 1000; ++ms) {
    room.update([](const params::Params& p) { return p; });
    if (room.begin_render(burst_start + std::chrono::milliseconds(ms))) ++frames;
  }
  EXPECT_LE(frames, 30 + 2);
  EXPECT_GE(frames, 28);
}

TEST_F(RoomTest, PausedAndUnchangedIsNeverDue) {
  room.update([&](const params::Params& p) {
    auto q = p;
    q.animation.playing = false;
    return q;
  });
  auto viewer = std::make_shared<Recorder>();
  room.subscribe(viewer);
  const auto now = Clock::now();
  const auto job = room.begin_render(now);
  ASSERT_TRUE(job);
  EXPECT_FALSE(room.next_due(now + 10s));
  const double t = room.animation_time(now);
  EXPECT_DOUBLE_EQ(room.animation_time(now + 10s), t);
  room.publish(frame(job->seq, job->state->version));
  ASSERT_EQ(viewer->frames.size(), 1u);
  // a new viewer gets the current frame at once, and nothing is scheduled for it
  auto late = std::make_shared<Recorder>();
  room.subscribe(late);
  ASSERT_EQ(late->frames.size(), 1u);
  EXPECT_EQ(late->frames[0], viewer->frames[0]);
  EXPECT_FALSE(room.next_due(Clock::now() + 10s));
}

TEST_F(RoomTest, OlderFramesThanTheLatestAreDropped) {
  auto viewer = std::make_shared<Recorder>();
  room.subscribe(viewer);
  room.publish(frame(5, 1));
  room.publish(frame(4, 1));  // finished encoding later, but older
  room.publish(frame(6, 1));
  ASSERT_EQ(viewer->frames.size(), 2u);
  EXPECT_EQ(viewer->frames[1]->seq, 6u);
  EXPECT_EQ(metrics.dropped[static_cast<int>(DropReason::Stale)].load(), 1u);
  room.unsubscribe(viewer.get());
  room.publish(frame(7, 1));
  EXPECT_EQ(viewer->frames.size(), 2u);
  EXPECT_EQ(room.viewers(), 0u);
}

// Two encoder threads publish at once: the older frame, still being handed to the first
// viewer, must not reach the second after the newer one.
struct HoldsItsFirstFrame : Subscriber {
  std::mutex m;
  std::condition_variable cv;
  bool entered = false, released = false;
  void on_frame(FramePtr) override {
    std::unique_lock lock(m);
    if (entered) return;
    entered = true;
    cv.notify_all();
    cv.wait(lock, [&] { return released; });
  }
  void on_params(ParamsStatePtr) override {}
};

struct RecordsSeqs : Subscriber {
  std::mutex m;
  std::vector<std::uint64_t> seqs;
  void on_frame(FramePtr f) override {
    std::lock_guard lock(m);
    seqs.push_back(f->seq);
  }
  void on_params(ParamsStatePtr) override {}
};

TEST_F(RoomTest, ViewersGetFramesInOrderWhenTwoThreadsPublishAtOnce) {
  auto first = std::make_shared<HoldsItsFirstFrame>();
  auto second = std::make_shared<RecordsSeqs>();
  room.subscribe(first);
  room.subscribe(second);
  {
    std::lock_guard lock(second->m);
    second->seqs.clear();  // the frame a new viewer is greeted with, if any
  }
  std::thread older([&] { room.publish(frame(10, 1)); });
  {
    std::unique_lock lock(first->m);
    first->cv.wait(lock, [&] { return first->entered; });
  }
  std::thread newer([&] { room.publish(frame(11, 1)); });
  std::this_thread::sleep_for(100ms);  // time enough for frame 11 to overtake, were it let
  {
    std::lock_guard lock(first->m);
    first->released = true;
  }
  first->cv.notify_all();
  older.join();
  newer.join();
  std::lock_guard lock(second->m);
  EXPECT_EQ(second->seqs, (std::vector<std::uint64_t>{10, 11}));
}

TEST(RoomRegistry, NamesAndLimit) {
  params::ParamTable table;
  Metrics metrics;
  RoomRegistry rooms(table, metrics, 2, {});
  EXPECT_TRUE(valid_room_name("a-1"));
  EXPECT_FALSE(valid_room_name(""));
  EXPECT_FALSE(valid_room_name("A"));
  EXPECT_FALSE(valid_room_name("a_b"));
  EXPECT_FALSE(valid_room_name(std::string(33, 'a')));
  EXPECT_TRUE(valid_room_name(std::string(32, 'a')));
  EXPECT_EQ(rooms.get_or_create("default").room, rooms.default_room());
  EXPECT_EQ(rooms.get_or_create("Bad").status, RoomRegistry::Status::BadName);
  EXPECT_EQ(rooms.get_or_create("two").status, RoomRegistry::Status::Ok);
  EXPECT_EQ(rooms.get_or_create("three").status, RoomRegistry::Status::Full);
  EXPECT_EQ(metrics.refused[static_cast<int>(Refusal::MaxRooms)].load(), 1u);
}

TEST(Metrics, PrometheusTextHasEveryFamily) {
  Metrics m;
  m.render_seconds.observe(0.003);
  m.drop(DropReason::Superseded);
  const std::string text = m.prometheus();
  for (const char* needle :
       {"litstream_frames_rendered_total 0",
        "litstream_frames_dropped_total{reason=\"superseded\"} 1",
        "litstream_render_seconds_bucket{le=\"0.004\"} 1", "litstream_render_seconds_count 1",
        "# TYPE litstream_encode_seconds histogram", "litstream_viewers{transport=\"ws\"} 0"})
    EXPECT_NE(text.find(needle), std::string::npos) << needle;
}

}  // namespace
}  // namespace litstream::stream
