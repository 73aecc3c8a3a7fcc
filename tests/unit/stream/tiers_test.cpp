// Quality tiers in the frame path without a renderer: the room asks for the tiers its viewers
// take (only those), a drag's frames are interactive and a still follows 150 ms after the last
// change, the encoder makes each tier once (half size for small) and publishes them together,
// and a viewer's tier falls back to the nearest one encoded.
#include <gtest/gtest.h>

#include <chrono>
#include <memory>
#include <thread>

#include "encode/downscale.hpp"
#include "render/renderer.hpp"
#include "stream/encoder_pool.hpp"
#include "stream/metrics.hpp"
#include "stream/room.hpp"

namespace litstream::stream {
namespace {

using namespace std::chrono_literals;
using Clock = Room::Clock;

struct TierViewer : Subscriber {
  explicit TierViewer(Tier live) : live(live) {}
  Tier frame_tier(FrameRole role) const override {
    return role == FrameRole::Interactive ? lighter_of(live, Tier::Lighter) : live;
  }
  void on_frame(FramePtr f) override { frames.push_back(std::move(f)); }
  void on_params(ParamsStatePtr) override {}
  Tier live;
  std::vector<FramePtr> frames;
};

class TiersTest : public ::testing::Test {
 protected:
  void pause() {
    room.update([](const params::Params& p) {
      auto q = p;
      q.animation.playing = false;
      return q;
    });
  }
  void change() {
    room.update([](const params::Params& p) {
      auto q = p;
      q.material.shininess += 1;
      return q;
    });
  }
  params::ParamTable table;
  Metrics metrics;
  Room room{"r", table, metrics, [] {}};
};

TEST_F(TiersTest, TheRoomAsksOnlyForTheTiersItsViewersTake) {
  auto full = std::make_shared<TierViewer>(Tier::Full);
  room.subscribe(full);
  auto job = room.begin_render(Clock::now());
  ASSERT_TRUE(job);
  TierSet only_full;
  only_full.add(Tier::Full);
  EXPECT_EQ(job->tiers, only_full) << "every viewer on full: nothing else is encoded";
  auto small = std::make_shared<TierViewer>(Tier::Small);
  room.subscribe(small);
  room.redraw();
  job = room.begin_render(Clock::now() + 1s);
  ASSERT_TRUE(job);
  EXPECT_TRUE(job->tiers.has(Tier::Full));
  EXPECT_TRUE(job->tiers.has(Tier::Small));
  EXPECT_FALSE(job->tiers.has(Tier::Lighter));
}

TEST_F(TiersTest, ADragIsInteractiveAndAStillFollowsItsLastChange) {
  auto viewer = std::make_shared<TierViewer>(Tier::Full);
  room.subscribe(viewer);
  pause();
  auto t = Clock::now();
  ASSERT_TRUE(room.begin_render(t));
  std::this_thread::sleep_for(250ms);  // the pause was a change: the next is not close to it
  change();                            // one change alone is no drag
  auto job = room.begin_render(Clock::now() + 1s);
  ASSERT_TRUE(job);
  EXPECT_EQ(job->role, FrameRole::Live);
  change();
  change();  // two within 200 ms: a drag
  const auto last = Clock::now();
  job = room.begin_render(last + 2s);
  ASSERT_TRUE(job);
  EXPECT_EQ(job->role, FrameRole::Interactive);
  EXPECT_TRUE(job->tiers.has(Tier::Lighter));
  EXPECT_FALSE(job->tiers.has(Tier::Full)) << "a drag goes out lighter";
  const auto due = room.next_due(last + 2s);
  ASSERT_TRUE(due) << "paused, yet the still is due";
  EXPECT_LE(*due - last, 2s);
  job = room.begin_render(last + 3s);
  ASSERT_TRUE(job);
  EXPECT_EQ(job->role, FrameRole::Still);
  EXPECT_TRUE(job->tiers.has(Tier::Full));
  EXPECT_FALSE(room.next_due(last + 10s)) << "after the still: nothing until the next change";
}

TEST(Tiers, AViewerGetsItsTierOrTheNearestEncoded) {
  auto full = std::make_shared<Frame>();
  auto small = std::make_shared<Frame>();
  small->tier = Tier::Small;
  full->tiers[static_cast<std::size_t>(Tier::Small)] = small;
  const FramePtr published = full;
  EXPECT_EQ(frame_at_tier(published, Tier::Full), published);
  EXPECT_EQ(frame_at_tier(published, Tier::Small), small);
  EXPECT_EQ(frame_at_tier(published, Tier::Lighter), small) << "lighter first";
  auto lighter_only = std::make_shared<Frame>();
  lighter_only->tier = Tier::Lighter;
  EXPECT_EQ(frame_at_tier(lighter_only, Tier::Full), lighter_only);
  EXPECT_EQ(frame_at_tier(lighter_only, Tier::Small), lighter_only) << "else the heavier";
  EXPECT_EQ(tier_quality(Tier::Full, 80), 80);
  EXPECT_EQ(tier_quality(Tier::Lighter, 80), 50);
  EXPECT_EQ(tier_quality(Tier::Small, 80, FrameRole::Interactive), 50);
  EXPECT_EQ(parse_tier("small"), Tier::Small);
  EXPECT_FALSE(parse_tier("tiny"));
}

TEST(Tiers, TheHalfSizeIsTheRoundedMeanOfEachTwoByTwoBox) {
  const std::vector<std::uint8_t> rgba{0, 10, 20, 255, 2,  10, 20,  255, 100, 0,  0,   0,  200,
                                       0, 0,  0,  1,   10, 21, 255, 2,   10,  21, 255, 50, 0,
                                       0, 0,  50, 0,   0,  0,  9,   9,   9,   9,  9,   9,  9,
                                       9, 9,  9,  9,   9,  9,  9,   9,   9,   9,  9,   9,  9,
                                       9, 9,  9,  9,   9,  9,  9,   9,   9,   9,  9,   9};  // 4x4
  std::vector<std::uint8_t> half;
  encode::downscale_half(rgba.data(), 4, 4, half);
  ASSERT_EQ(half.size(), 2u * 2u * 4u);
  EXPECT_EQ(std::vector<std::uint8_t>(half.begin(), half.begin() + 8),
            (std::vector<std::uint8_t>{1, 10, 21, 255, 100, 0, 0, 0}));
  EXPECT_EQ(half[8], 9);
  // A wider picture takes the vector path: within 1 of the exact rounded mean everywhere.
  constexpr int kW = 22, kH = 6;  // 11 pixels a row out: 8 by vector, 3 by the word loop
  std::vector<std::uint8_t> wide(kW * kH * 4);
  for (std::size_t i = 0; i < wide.size(); ++i) wide[i] = std::uint8_t((i * 97 + i / 7) & 255);
  encode::downscale_half(wide.data(), kW, kH, half);
  ASSERT_EQ(half.size(), std::size_t(kW / 2 * kH / 2 * 4));
  for (int y = 0; y < kH / 2; ++y)
    for (int x = 0; x < kW / 2; ++x)
      for (int c = 0; c < 4; ++c) {
        const auto at = [&](int yy, int xx) { return int(wide[(yy * kW + xx) * 4 + c]); };
        const int exact = (at(2 * y, 2 * x) + at(2 * y, 2 * x + 1) + at(2 * y + 1, 2 * x) +
                           at(2 * y + 1, 2 * x + 1) + 2) /
                          4;
        EXPECT_NEAR(half[(y * (kW / 2) + x) * 4 + c], exact, 1) << x << "," << y << "," << c;
      }
}

TEST(Tiers, TheEncoderMakesEachTierOnceAndPublishesThemTogether) {
  params::ParamTable table;
  Metrics metrics;
  auto room = std::make_shared<Room>("r", table, metrics, [] {});
  auto viewer = std::make_shared<TierViewer>(Tier::Full);
  room->subscribe(viewer);
  auto state = std::make_shared<ParamsState>();
  state->version = 3;
  render::RgbaFrame rgba{64, 32, std::vector<std::uint8_t>(64 * 32 * 4, 128)};
  int released = 0;
  EncoderPool pool(metrics, [&](int) { ++released; });
  RenderJob job{state, 1.0, 1};
  job.tiers.add(Tier::Full);
  job.tiers.add(Tier::Small);
  pool.start(1);
  pool.push(EncodeJob{room, {}, job, 0, &rgba, Clock::now(), ImageEncoding::Jpeg});
  pool.stop();
  ASSERT_EQ(viewer->frames.size(), 1u);
  const FramePtr& f = viewer->frames[0];
  EXPECT_EQ(f->tier, Tier::Full);
  EXPECT_EQ(f->width, 64);
  const FramePtr small = frame_at_tier(f, Tier::Small);
  ASSERT_NE(small, f);
  EXPECT_EQ(small->width, 32);
  EXPECT_EQ(small->height, 16);
  EXPECT_EQ(small->seq, f->seq);
  EXPECT_NE(small->meta_json.find(R"("tier":"small")"), std::string::npos) << small->meta_json;
  EXPECT_NE(f->meta_json.find(R"("tier":"full")"), std::string::npos);
  EXPECT_EQ(released, 1);
  EXPECT_EQ(metrics.frames_encoded.load(), 1u) << "one frame, in two tiers";
  EXPECT_EQ(metrics.tier_frames[0].load(), 1u);
  EXPECT_EQ(metrics.tier_frames[1].load(), 0u);
  EXPECT_EQ(metrics.tier_frames[2].load(), 1u);
}

}  // namespace
}  // namespace litstream::stream
