// Quality tiers per link (docs/performance.md, "Quality per link"): a viewer behind a slow link
// (the pacing relay, server/bench/pacing_relay.hpp) steps down to a lighter tier and keeps
// its motion while the unshaped viewer of the same room stays on the full tier; a pinned
// viewer stays full; a client's cap bounds its bytes; a drag goes out lighter and a full still
// follows; an MJPEG viewer follows its own socket and cap too; bad values are refused with the
// connection kept (a 400 on MJPEG). Every wait has a deadline; rates are compared with a viewer
// measured beside them, never with the wall clock alone, but for the cap's upper bound (a
// loaded machine only sends less).
#include <gtest/gtest.h>

#include <atomic>
#include <nlohmann/json.hpp>
#include <set>
#include <thread>
#include <vector>

#include "bench/pacing_relay.hpp"
#include "clients.hpp"
#include "server_process.hpp"
#include "timing.hpp"

namespace litstream::itest {
namespace {

using bench::LinkShape;
using bench::PacingRelay;

// A merge patch of `room` over REST: the version it made (-1: refused).
int patch(std::uint16_t port, const std::string& room, const std::string& body) {
  const auto r = http(port, "PATCH", "/api/rooms/" + room + "/params", body,
                      {{"Content-Type", "application/merge-patch+json"}});
  EXPECT_EQ(r.status, 200) << r.body;
  return r.status == 200 ? std::stoi(r.header("x-litstream-version")) : -1;
}

std::string tier_of(const WsClient::Frame& f) { return f.meta.value("tier", std::string()); }

// The answer to a view message: its "view" reply, or the "error" it got instead.
nlohmann::json view_answer(WsClient& ws, const std::string& message) {
  EXPECT_TRUE(ws.send_text(message));
  for (int i = 0; i < 500; ++i) {
    const auto m = ws.read(5s);
    if (!m) break;
    if (m->binary) continue;
    auto j = nlohmann::json::parse(m->data);
    if (j["type"] == "view" || j["type"] == "error") return j;
  }
  return {};
}

// Reads frames on every viewer at once, each on its own thread, until `control` has `enough`
// or `longest` passed: what each got (the frame messages, in order), in the same window.
std::vector<std::vector<nlohmann::json>> watch_together(const std::vector<WsClient*>& viewers,
                                                        std::size_t control, std::size_t enough,
                                                        std::chrono::milliseconds longest) {
  std::vector<std::vector<nlohmann::json>> seen(viewers.size());
  std::atomic<bool> stop{false};
  std::vector<std::thread> readers;
  const auto end = std::chrono::steady_clock::now() + longest;
  for (std::size_t i = 0; i < viewers.size(); ++i)
    readers.emplace_back([&, i] {
      while (!stop && std::chrono::steady_clock::now() < end) {
        const auto f = viewers[i]->read_frame(200ms);
        if (!f) continue;
        if (stop) break;  // the window closed while this one was read
        seen[i].push_back(f->meta);
        if (i == control && seen[i].size() >= enough) stop = true;
      }
    });
  for (auto& t : readers) t.join();
  return seen;
}

std::size_t count_tier(const std::vector<nlohmann::json>& frames, const std::string& tier,
                       std::size_t from = 0) {
  std::size_t n = 0;
  for (std::size_t i = from; i < frames.size(); ++i) n += frames[i].value("tier", "") == tier;
  return n;
}

TEST(ServerTiers, SlowLinkStepsDownWhileTheUnshapedViewerStaysFull) {
  ServerProcess server({}, {{"LITSTREAM_ADMIN_TOKEN", "tiers-admin"}});
  PacingRelay slow(server.port(), LinkShape{2e6, 40ms});
  WsClient fast(server.port(), "/ws");
  WsClient shaped(slow.port(), "/ws");
  // The full frame at 30 fps is about 8 Mbit/s: behind 2 Mbit/s it must step down, soon; the
  // unshaped viewer, read all along, stays on the full tier.
  const CpuPressure pressure;
  const auto settling = watch_together({&shaped, &fast}, 1, 90, scaled(15s));
  ASSERT_GE(settling[1].size(), 90u) << pressure.describe();
  EXPECT_GT(count_tier(settling[0], "small"), 0u) << "never stepped down to small";
  EXPECT_EQ(count_tier(settling[1], "full"), settling[1].size()) << "the unshaped viewer moved";
  // Settled: its frames keep pace with the unshaped viewer's, more than twice the share of
  // the room's rate that full frames could have through this link (7.6 of 30 fps).
  const auto settled = watch_together({&shaped, &fast}, 1, 60, scaled(10s));
  EXPECT_GE(settled[0].size(), settled[1].size() * 6 / 10)
      << "behind 2 Mbit/s: " << settled[0].size() << " frames against " << settled[1].size()
      << " unshaped; " << pressure.describe();
  EXPECT_EQ(count_tier(settled[0], "small"), settled[0].size()) << "no oscillation once settled";
  EXPECT_EQ(count_tier(settled[1], "full"), settled[1].size());
  for (const auto& meta : settled[0]) {
    EXPECT_EQ(meta["width"], 320);
    EXPECT_EQ(meta["height"], 240);
  }
  // The teacher's viewer list says each one's tier.
  const auto list = http(server.port(), "GET", "/api/rooms/default/viewers", "",
                         {{"Authorization", "Bearer tiers-admin"}});
  ASSERT_EQ(list.status, 200) << list.body;
  std::multiset<std::string> tiers;
  const nlohmann::json viewers = list.json()["viewers"];
  for (const auto& v : viewers) tiers.insert(v.value("tier", ""));
  EXPECT_EQ(tiers, (std::multiset<std::string>{"full", "small"})) << list.body;
}

TEST(ServerTiers, APinnedViewerStaysFullBehindASlowLink) {
  ServerProcess server;
  PacingRelay slow(server.port(), LinkShape{2e6, 40ms});
  WsClient shaped(slow.port(), "/ws");
  const auto reply = view_answer(shaped, R"({"type":"view","render":"server","tier":"full"})");
  ASSERT_EQ(reply["type"], "view") << reply.dump();
  WsClient fast(server.port(), "/ws");  // the control: frames come while the pinned one reads
  const auto seen = watch_together({&shaped, &fast}, 1, 90, scaled(15s));
  ASSERT_GE(seen[1].size(), 90u);
  ASSERT_FALSE(seen[0].empty());
  // Frames put before the view message applied may be of any tier; all after it are full.
  const std::size_t after = seen[0].size() / 3;
  EXPECT_EQ(count_tier(seen[0], "full", after), seen[0].size() - after);
}

TEST(ServerTiers, BadViewChoicesAreRefusedAndTheConnectionStays) {
  ServerProcess server;
  WsClient ws(server.port(), "/ws");
  ASSERT_TRUE(ws.read_frame(10s));
  struct Bad {
    const char* message;
    const char* path;
  };
  for (const Bad& bad : {
           Bad{R"({"type":"view","render":"server","max_kbps":"fast"})", "/max_kbps"},
           Bad{R"({"type":"view","render":"server","max_kbps":-5})", "/max_kbps"},
           Bad{R"({"type":"view","render":"server","max_kbps":10})", "/max_kbps"},
           Bad{R"({"type":"view","render":"server","max_kbps":1e12})", "/max_kbps"},
           Bad{R"({"type":"view","render":"server","tier":"tiny"})", "/tier"},
           Bad{R"({"type":"view","render":"server","tier":7})", "/tier"},
           Bad{R"({"type":"view","render":"browser","max_kbps":500})", "/max_kbps"},
           Bad{R"({"type":"view","render":"browser","tier":"full"})", "/tier"},
       }) {
    const auto answer = view_answer(ws, bad.message);
    EXPECT_EQ(answer["type"], "error") << bad.message << " -> " << answer.dump();
    EXPECT_EQ(answer["path"], bad.path) << bad.message;
    EXPECT_FALSE(answer.value("error", "").empty());
  }
  // Nothing half-applied: still a server-drawn viewer on the full tier, frames coming.
  for (int i = 0; i < 5; ++i) {
    const auto f = ws.read_frame(10s);
    ASSERT_TRUE(f) << "the connection stays";
    EXPECT_EQ(tier_of(*f), "full");
  }
  const auto ok = view_answer(ws, R"({"type":"view","render":"server","max_kbps":2000})");
  EXPECT_EQ(ok["type"], "view") << ok.dump();
}

TEST(ServerTiers, TheClientsCapBoundsItsBytes) {
  ServerProcess server;
  WsClient capped(server.port(), "/ws");
  const auto reply = view_answer(capped, R"({"type":"view","render":"server","max_kbps":800})");
  ASSERT_EQ(reply["type"], "view") << reply.dump();
  ASSERT_TRUE(capped.read_frame(10s));
  // Settled on its cap: 100 kB/s. An upper bound holds on any machine: a loaded one only
  // sends less; one frame may come ahead of the bucket. Read all along (what a socket holds
  // unread would come at once).
  for (const auto settle = std::chrono::steady_clock::now() + 2s;
       std::chrono::steady_clock::now() < settle;)
    capped.read_frame(1s);
  const auto start = std::chrono::steady_clock::now();
  std::size_t bytes = 0;
  int frames = 0;
  std::string tier;
  while (std::chrono::steady_clock::now() - start < 3s) {
    const auto f = capped.read_frame(1s);
    if (!f) continue;
    bytes += f->jpeg.size();
    ++frames;
    tier = tier_of(*f);
  }
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  EXPECT_GT(frames, 0);
  EXPECT_LE(double(bytes), 100e3 * seconds * 1.1 + 35e3) << frames << " frames";
  EXPECT_EQ(tier, "small") << "800 kbit/s carries no full frames at 30 fps";
}

TEST(ServerTiers, ADragGoesOutLighterAndAFullStillFollows) {
  ServerProcess server;
  WsClient ws(server.port(), "/ws");
  patch(server.port(), "default", R"({"animation":{"playing":false}})");
  ASSERT_TRUE(ws.read_frame(10s));
  int version = 0;
  for (int i = 0; i < 8; ++i) {  // 20 a second: a drag
    version = patch(server.port(), "default",
                    R"({"light":{"position":[)" + std::to_string(i) + R"(,2,2]}})");
    std::this_thread::sleep_for(50ms);
  }
  std::vector<nlohmann::json> frames;
  const auto end = std::chrono::steady_clock::now() + scaled(10s);
  while (std::chrono::steady_clock::now() < end) {  // until the still of the last version
    const auto f = ws.read_frame(1s);
    if (!f) continue;
    frames.push_back(f->meta);
    if (f->meta["version"] == version && tier_of(*f) == "full") break;
  }
  ASSERT_FALSE(frames.empty());
  EXPECT_GT(count_tier(frames, "lighter"), 0u) << "the drag's frames are lighter";
  EXPECT_EQ(frames.back()["version"], version);
  EXPECT_EQ(frames.back()["tier"], "full") << "a full still follows the last change";
  EXPECT_EQ(frames.back()["width"], 640);
}

// Reads `mjpeg`'s parts until one is half the room's 640x480 (true) or `deadline` passed.
bool reads_a_small_part(MjpegClient& mjpeg, std::chrono::milliseconds deadline) {
  const auto end = std::chrono::steady_clock::now() + deadline;
  while (std::chrono::steady_clock::now() < end) {
    const auto part = mjpeg.next_part(2s);
    if (!part) continue;
    const auto jpeg = decode_jpeg(*part);
    EXPECT_TRUE(jpeg) << "not a JPEG";
    if (jpeg && jpeg->width == 320 && jpeg->height == 240) return true;
  }
  return false;
}

TEST(ServerTiers, MjpegFollowsItsLinkAndItsCapAndRefusesABadOne) {
  ServerProcess server;
  for (const char* bad : {"abc", "-1", "5", "1e12", ""}) {
    const auto r = http_header(server.port(), std::string("/stream.mjpg?max_kbps=") + bad);
    EXPECT_EQ(r.status, 400) << bad;
  }
  MjpegClient capped(server.port(), "/stream.mjpg?max_kbps=800");
  ASSERT_EQ(capped.status(), 200);
  EXPECT_TRUE(reads_a_small_part(capped, scaled(10s)))
      << "an MJPEG viewer capped at 800 kbit/s gets half-size frames";
  PacingRelay slow(server.port(), LinkShape{2e6, 40ms});
  MjpegClient shaped(slow.port(), "/stream.mjpg");
  ASSERT_EQ(shaped.status(), 200);
  EXPECT_TRUE(reads_a_small_part(shaped, scaled(10s)))
      << "an MJPEG viewer behind 2 Mbit/s steps down by its own socket";
}

}  // namespace
}  // namespace litstream::itest
