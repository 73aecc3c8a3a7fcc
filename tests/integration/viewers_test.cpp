// Each student's link, for the teacher (docs/classroom.md): GET /api/rooms/{room}/viewers lists
// a room's WebSocket and MJPEG viewers with what each was sent and its round-trip time; a
// WebSocket viewer that never answers a ping is closed after 3 missed pongs and counted; the
// round trips are a histogram in /metrics; the teacher's grid carries each room's worst link.
#include <gtest/gtest.h>

#include "clients.hpp"
#include "server_process.hpp"
#include "timing.hpp"

namespace litstream::itest {
namespace {

using nlohmann::json;
using Headers = std::vector<std::pair<std::string, std::string>>;

const std::string kAdmin = "viewers-Admin-31d7";
const Headers kAsAdmin{{"Authorization", "Bearer " + kAdmin}};

std::vector<std::pair<std::string, std::string>> admin_mode() {
  return {{"LITSTREAM_ADMIN_TOKEN", kAdmin}};
}

// A new room (admin mode: the admin makes it) with `patch` applied.
void make_room(std::uint16_t port, const std::string& room, const std::string& patch) {
  Headers headers = kAsAdmin;
  headers.emplace_back("Content-Type", "application/json");
  const auto made = http(port, "POST", "/api/rooms", json{{"name", room}}.dump(), headers);
  ASSERT_EQ(made.status, 201) << made.body;
  const auto r = http(port, "PATCH", "/api/rooms/" + room + "/params", patch, headers);
  ASSERT_EQ(r.status, 200) << r.body;
}

json viewers_of(std::uint16_t port, const std::string& room) {
  const auto r = http(port, "GET", "/api/rooms/" + room + "/viewers", "", kAsAdmin);
  EXPECT_EQ(r.status, 200) << r.body;
  return r.status == 200 ? r.json() : json::object();
}

double server_metric(std::uint16_t port, const std::string& name_and_labels) {
  return metric(http(port, "GET", "/metrics").body, name_and_labels);
}

const char kWsViewers[] = "litstream_viewers{transport=\"ws\"}";
const char kUnresponsive[] = "litstream_viewers_unresponsive_total";

const json* of_kind(const json& list, const std::string& kind) {
  for (const auto& v : list["viewers"])
    if (v["kind"] == kind) return &v;
  return nullptr;
}

TEST(Viewers, EachViewerIsListedWithItsLink) {
  ServerProcess server({}, admin_mode());
  const auto port = server.port();
  make_room(port, "lab", R"({"stream":{"width":320,"height":240,"fps":15}})");
  WsClient ws(port, "/api/rooms/lab/ws");
  MjpegClient mjpeg(port, "/api/rooms/lab/stream.mjpg");
  ASSERT_EQ(mjpeg.status(), 200);

  // Both read all along (the WebSocket client answers pings while it reads), until the list
  // shows frames to both and a round trip for the WebSocket: its first pong, then a rate over
  // a whole second.
  json list;
  const bool measured = wait_until(
      [&] {
        for (int i = 0; i < 5; ++i) {
          ws.read_frame(1s);
          mjpeg.next_part(1s);
        }
        list = viewers_of(port, "lab");
        const json* w = of_kind(list, "websocket");
        const json* m = of_kind(list, "mjpeg");
        return w && m && (*w)["fps"].get<double>() > 0 && (*m)["fps"].get<double>() > 0 &&
               (*w)["rtt_ms"].is_number();
      },
      scaled(30s), 0ms);
  ASSERT_TRUE(measured) << list.dump();
  EXPECT_EQ(list["room"], "lab");
  ASSERT_EQ(list["viewers"].size(), 2u) << list.dump();
  const json& w = *of_kind(list, "websocket");
  const json& m = *of_kind(list, "mjpeg");
  for (const json* v : {&w, &m}) {
    EXPECT_EQ((*v)["client"], "127.0.0.1");
    EXPECT_EQ((*v)["render"], "server");
    EXPECT_EQ((*v)["format"], "jpeg");
    EXPECT_GT((*v)["bytes_per_second"].get<double>(), 1000.0) << "JPEGs of 320x240";
    EXPECT_GT((*v)["frames_sent"].get<int>(), 0);
    EXPECT_GE((*v)["dropped"].get<int>(), 0);
    EXPECT_TRUE((*v)["connected_seconds"].is_number());
  }
  EXPECT_GT(w["rtt_ms"].get<double>(), 0.0);
  EXPECT_LT(w["rtt_ms"].get<double>(), 10000.0);
  EXPECT_TRUE(m["rtt_ms"].is_null()) << "MJPEG has no pings";
  ASSERT_TRUE(list["link"].is_object());
  EXPECT_EQ(list["link"]["viewers"], 2);

  // A viewer that switches to drawing in the browser is listed so.
  ASSERT_TRUE(ws.send_text(R"({"type":"view","render":"browser","format":"json"})"));
  ASSERT_TRUE(ws.read_type("view", 5s));
  const json after_switch = viewers_of(port, "lab");
  const json* switched = of_kind(after_switch, "websocket");
  ASSERT_TRUE(switched);
  EXPECT_EQ((*switched)["render"], "browser");
  EXPECT_EQ((*switched)["format"], "json");

  // Every pong is in the histogram.
  const std::string metrics = http(port, "GET", "/metrics").body;
  EXPECT_NE(metrics.find("# TYPE litstream_viewer_rtt_seconds histogram"), std::string::npos);
  EXPECT_GE(metric(metrics, "litstream_viewer_rtt_seconds_count"), 1.0);
  EXPECT_GE(metric(metrics, "litstream_viewer_rtt_seconds_bucket{le=\"+Inf\"}"), 1.0);
  EXPECT_EQ(metric(metrics, kUnresponsive), 0.0);
}

TEST(Viewers, TheListIsTheTeachersOnly) {
  ServerProcess open_server;
  EXPECT_EQ(http(open_server.port(), "GET", "/api/rooms/default/viewers").status, 403)
      << "outside admin mode";
  ServerProcess server({}, admin_mode());
  const auto port = server.port();
  EXPECT_EQ(http(port, "GET", "/api/rooms/default/viewers").status, 401);
  EXPECT_EQ(
      http(port, "GET", "/api/rooms/default/viewers", "", {{"Authorization", "Bearer x"}}).status,
      403);
  EXPECT_EQ(http(port, "GET", "/api/rooms/nobody/viewers", "", kAsAdmin).status, 404);
  EXPECT_EQ(http(port, "GET", "/api/rooms/nobody/params").status, 404)
      << "asking for its viewers made no room";
  const auto empty = viewers_of(port, "default");
  EXPECT_EQ(empty["viewers"], json::array());
  EXPECT_TRUE(empty["link"].is_null());
}

// Behind a trusted proxy the list names the student, as the proxy's header does.
TEST(Viewers, BehindATrustedProxyEachViewerIsTheStudent) {
  ServerProcess server({"--trusted-proxy", "127.0.0.1"}, admin_mode());
  const auto port = server.port();
  make_room(port, "lab", R"({"stream":{"width":160,"height":120}})");
  WsClient student(port, "/api/rooms/lab/ws", 0, {{"X-Forwarded-For", "203.0.113.7"}});
  ASSERT_TRUE(student.read_frame(scaled(10s)));
  const json list = viewers_of(port, "lab");
  ASSERT_EQ(list["viewers"].size(), 1u) << list.dump();
  EXPECT_EQ(list["viewers"][0]["client"], "203.0.113.7");
}

// The silent viewer did the upgrade and then never reads nor writes: its kernel buffers take
// what the server sends at first, but no pong ever comes back. The server pings at once and
// every 2 s; after the third ping missed it closes the socket outright and counts it. The check
// is the event (within a deadline far beyond the 6 s it takes) and the bytes the viewer was
// sent: exactly 3 pings, then the end of the connection without a close frame.
TEST(Viewers, AViewerThatMissesThreePongsIsClosedAndCounted) {
  ServerProcess server({}, admin_mode());
  const auto port = server.port();
  // A still room: a few small frames, so the silent viewer's buffers never fill.
  make_room(port, "quiet",
            R"({"animation":{"playing":false},"stream":{"width":160,"height":120,"fps":5}})");
  SilentWsClient silent(port, "/api/rooms/quiet/ws");
  WsClient healthy(port, "/api/rooms/quiet/ws");
  ASSERT_TRUE(healthy.read_frame(scaled(10s)));
  const auto unresponsive = [&] { return server_metric(port, kUnresponsive); };
  const bool closed = wait_until(
      [&] {
        healthy.read(200ms);  // the healthy viewer answers its pings meanwhile
        return unresponsive() >= 1.0;
      },
      scaled(60s), 0ms);
  ASSERT_TRUE(closed) << "the silent viewer was never closed";
  ASSERT_TRUE(wait_until(  // its session has ended: only the healthy viewer's is left
      [&] { return server_metric(port, kWsViewers) == 1.0; }, scaled(30s)));
  const auto drained = silent.drain();
  EXPECT_TRUE(drained.ended);
  int pings = 0, closes = 0;
  for (const auto& f : drained.frames) {
    pings += f.opcode == 9;
    closes += f.opcode == 8;
  }
  EXPECT_EQ(pings, 3) << "closed after the third missed pong";
  EXPECT_EQ(closes, 0) << "closed outright: a close frame could wait behind a stalled write";

  const auto list = viewers_of(port, "quiet");
  ASSERT_EQ(list["viewers"].size(), 1u) << "only the healthy viewer is left: " << list.dump();
  EXPECT_TRUE(list["viewers"][0]["rtt_ms"].is_number());
  ASSERT_TRUE(healthy.send_text(R"({"type":"params","patch":{"material":{"shininess":12}}})"));
  EXPECT_TRUE(healthy.read_frame(scaled(10s))) << "the healthy viewer still streams";
  EXPECT_EQ(unresponsive(), 1.0) << "a viewer that reads answers its pings";
}

// A viewer whose socket is full has a frame write stuck in flight: a close frame would wait
// behind it for ever. It is closed all the same, 3 missed pongs after it joined.
TEST(Viewers, AStalledViewerIsClosedThoughAWriteToItNeverEnds) {
  ServerProcess server({}, admin_mode());
  const auto port = server.port();
  make_room(port, "busy", R"({"stream":{"width":640,"height":480,"fps":30,"quality":95}})");
  // Never reads, with a small receive buffer: its socket fills with the first frames.
  SilentWsClient stalled(port, "/api/rooms/busy/ws", 4096);
  json list;
  const bool stuck = wait_until(
      [&] {
        list = viewers_of(port, "busy");
        return list["viewers"].size() == 1 && list["viewers"][0]["dropped"].get<int>() >= 5;
      },
      scaled(30s));
  ASSERT_TRUE(stuck) << "its frames were never replaced for a busy socket: " << list.dump();
  const bool closed =
      wait_until([&] { return server_metric(port, kUnresponsive) >= 1.0; }, scaled(60s));
  ASSERT_TRUE(closed) << "a viewer stuck in a write was never counted as closed";
  EXPECT_EQ(viewers_of(port, "busy")["viewers"], json::array());
  // The session ends (and its gauge drops) only once its stuck write has ended too.
  ASSERT_TRUE(wait_until([&] { return server_metric(port, kWsViewers) == 0.0; }, scaled(30s)))
      << "the connection of a viewer stuck in a write stayed open";
  EXPECT_TRUE(stalled.drain().ended) << "the server ended the connection";
}

// The teacher's grid carries each room's worst link with the listing, once a second.
TEST(Viewers, TheTeachersGridCarriesEachRoomsWorstLink) {
  ServerProcess server({}, admin_mode());
  const auto port = server.port();
  make_room(port, "watched", R"({"stream":{"width":160,"height":120,"fps":10}})");
  make_room(port, "empty", R"({"stream":{"width":160,"height":120}})");
  WsClient student(port, "/api/rooms/watched/ws");
  WsClient grid(port, "/api/class/ws");
  ASSERT_TRUE(grid.send_text(json{{"type", "auth"}, {"token", kAdmin}}.dump()));
  json watched, empty;
  const bool carried = wait_until(
      [&] {
        student.read_frame(500ms);
        const auto rooms = grid.read_type("rooms", 500ms);
        if (!rooms) return false;
        for (const auto& r : (*rooms)["rooms"]) {
          if (r["name"] == "watched") watched = r;
          if (r["name"] == "empty") empty = r;
        }
        return watched.contains("link") && watched["link"].is_object() &&
               watched["link"]["rtt_ms"].is_number();
      },
      scaled(30s), 0ms);
  ASSERT_TRUE(carried) << watched.dump();
  EXPECT_EQ(watched["link"]["viewers"], 1);
  EXPECT_GE(watched["link"]["behind"].get<int>(), 0);
  EXPECT_TRUE(watched["link"]["fps"].is_number());
  EXPECT_TRUE(empty["link"].is_null()) << "nobody watches it: " << empty.dump();
  const json listing = http(port, "GET", "/api/rooms").json();
  for (const auto& r : listing["rooms"])
    EXPECT_FALSE(r.contains("link")) << "GET /api/rooms is anyone's: no viewer's link in it";
}

}  // namespace
}  // namespace litstream::itest
