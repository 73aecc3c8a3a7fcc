// The pieces behind the class render switch and the teacher's load panel: which setting a
// room follows, when a room counts as behind its fps, and the process's cores busy.
#include <gtest/gtest.h>

#include <time.h>

#include <chrono>

#include "net/process_cpu.hpp"
#include "net/server_load.hpp"
#include "stream/class_renders.hpp"

namespace litstream {
namespace {

using stream::ClassRenders;
using stream::RenderChoice;

TEST(ClassRenders, AClassSettingWinsOverTheServersWhichWinsOverTheDefault) {
  ClassRenders r(RenderChoice::Auto);
  EXPECT_EQ(r.for_room("physics-01"), RenderChoice::Auto) << "--default-render";
  EXPECT_EQ(r.for_class(""), RenderChoice::Auto);
  r.set("", RenderChoice::Server);
  EXPECT_EQ(r.for_room("physics-01"), RenderChoice::Server);
  EXPECT_EQ(r.for_room("loner"), RenderChoice::Server) << "a room of no class";
  r.set("physics", RenderChoice::Browser);
  EXPECT_EQ(r.for_room("physics-01"), RenderChoice::Browser);
  EXPECT_EQ(r.for_room("chem-01"), RenderChoice::Server);
  EXPECT_EQ(r.for_class("physics"), RenderChoice::Browser);
  EXPECT_EQ(r.all(), (std::map<std::string, std::string>{{"", "server"}, {"physics", "browser"}}));
  r.restore({{"chem", "auto"}, {"Bad Class", "browser"}, {"bio", "gpu"}, {"", "browser"}});
  EXPECT_EQ(r.all(), (std::map<std::string, std::string>{{"", "browser"}, {"chem", "auto"}}))
      << "what a saved file may not hold is dropped";
  EXPECT_EQ(r.for_room("physics-01"), RenderChoice::Browser) << "restore replaces";
}

TEST(RenderChoice, NamesAreExactlyTheDocumentedOnes) {
  for (const auto c : {RenderChoice::Server, RenderChoice::Browser, RenderChoice::Auto})
    EXPECT_EQ(stream::parse_render_choice(stream::render_choice_name(c)), c);
  for (const char* bad : {"", "Server", "browser ", "gpu", "compare"})
    EXPECT_FALSE(stream::parse_render_choice(bad)) << bad;
}

TEST(ServerLoad, ARoomIsBehindWhenItMissesItsFpsByMoreThanAFrameOrTenPercent) {
  EXPECT_FALSE(net::behind_target(0.0, 0.0)) << "no target: a still or unwatched room";
  EXPECT_FALSE(net::behind_target(29.5, 30.0));
  EXPECT_FALSE(net::behind_target(27.0, 30.0));
  EXPECT_TRUE(net::behind_target(26.9, 30.0));
  EXPECT_TRUE(net::behind_target(13.5, 30.0)) << "30 rooms on 2 cores";
  EXPECT_FALSE(net::behind_target(4.1, 5.0)) << "one frame of slack at low rates";
  EXPECT_TRUE(net::behind_target(3.9, 5.0));
}

double process_cpu_seconds() {
  timespec t{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + t.tv_nsec / 1e9;
}

TEST(ProcessCpu, CountsTheCpuSecondsThisProcessBurns) {
  net::ProcessCpu cpu;
  // Burn 0.3 s of CPU, however long a loaded machine takes to give them: the sample must
  // count those seconds (cores busy × window), not the wall-clock time.
  const double start = process_cpu_seconds();
  volatile double sink = 0;
  while (process_cpu_seconds() - start < 0.3) sink = sink + 1.0;
  const auto busy = cpu.sample();
  EXPECT_GE(busy.window_s, 0.3 - 0.01);
  EXPECT_NEAR(busy.cores_busy * busy.window_s, 0.3, 0.05);
  EXPECT_LE(busy.cores_busy, 1.05) << "one thread keeps at most one core busy";
}

}  // namespace
}  // namespace litstream
