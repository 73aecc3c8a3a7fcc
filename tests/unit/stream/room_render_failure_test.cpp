// A room's render failures: its viewers are told once when they start (and a viewer joining
// while they last is told too), the gauge counts failing rooms, a good frame ends it.
#include <gtest/gtest.h>

#include "stream/metrics.hpp"
#include "stream/room.hpp"

namespace litstream::stream {
namespace {

struct ErrorRecorder : Subscriber {
  std::vector<std::string> errors;
  void on_frame(FramePtr) override {}
  void on_params(ParamsStatePtr) override {}
  void on_render_error(const std::string& message) override { errors.push_back(message); }
};

TEST(RoomRenderFailure, ViewersAreToldOnceWhenFailingStarts) {
  params::ParamTable table;
  Metrics metrics;
  Room room("r", table, metrics, [] {});
  auto viewer = std::make_shared<ErrorRecorder>();
  room.subscribe(viewer);
  EXPECT_TRUE(room.render_failed("texture broken.jpg: not a readable JPEG"));
  for (int i = 0; i < 30; ++i)
    EXPECT_FALSE(room.render_failed("texture broken.jpg: not a readable JPEG"));
  ASSERT_EQ(viewer->errors.size(), 1u);
  EXPECT_EQ(viewer->errors[0], "render failed: texture broken.jpg: not a readable JPEG");
  EXPECT_EQ(metrics.rooms_render_failing.load(), 1);
  ASSERT_TRUE(room.render_failure());
  EXPECT_EQ(room.render_failure()->frames, 31u);

  auto late = std::make_shared<ErrorRecorder>();
  room.subscribe(late);  // joins while it fails: told at once
  ASSERT_EQ(late->errors.size(), 1u);

  const auto ended = room.render_ok();
  ASSERT_TRUE(ended);
  EXPECT_EQ(ended->frames, 31u);
  EXPECT_EQ(metrics.rooms_render_failing.load(), 0);
  EXPECT_FALSE(room.render_ok());  // only once
  EXPECT_FALSE(room.render_failure());

  EXPECT_TRUE(room.render_failed("again"));  // a new run of failures is told again
  EXPECT_EQ(viewer->errors.size(), 2u);
}

TEST(RoomRenderFailure, ADeletedFailingRoomLeavesTheGauge) {
  params::ParamTable table;
  Metrics metrics;
  {
    Room room("r", table, metrics, [] {});
    room.render_failed("x");
    EXPECT_EQ(metrics.rooms_render_failing.load(), 1);
  }
  EXPECT_EQ(metrics.rooms_render_failing.load(), 0);
}

}  // namespace
}  // namespace litstream::stream
