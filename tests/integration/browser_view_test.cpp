// Browser rendering through a real server (docs/browser-rendering.md): a viewer that asks for
// frame states gets them instead of JPEGs, on the frame rules (at once on a change, at
// stream.fps while animating, nothing while paused and unchanged), and a room whose viewers
// all draw themselves renders nothing; JSON states; switching back; textures, the schema's
// uniforms and every mesh in scene.glb, which the page loads once; a stalled viewer holds one
// pending state and does not slow a healthy one.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstring>
#include <fstream>
#include <functional>
#include <sstream>

#include "clients.hpp"
#include "server_process.hpp"
#include "timing.hpp"

namespace litstream::itest {
namespace {

bool is_state(const WsMessage& m) { return m.binary && m.data.substr(0, 4) == "LSF1"; }

double f64_at(const std::string& bytes, std::size_t at) {
  double v = 0.0;
  std::memcpy(&v, bytes.data() + at, sizeof v);
  return v;
}

// The messages that arrive within `window`, by kind.
struct Received {
  std::vector<std::string> states;  // binary frame states
  std::vector<nlohmann::json> texts;
  int jpegs = 0;
};
// Reads for `window`, or until `enough` says the test has what it waits for.
Received collect(WsClient& ws, std::chrono::milliseconds window,
                 const std::function<bool(const Received&)>& enough = {}) {
  Received r;
  const auto end = std::chrono::steady_clock::now() + window;
  while (std::chrono::steady_clock::now() < end && !(enough && enough(r))) {
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(
        end - std::chrono::steady_clock::now());
    const auto m = ws.read(std::max(left, std::chrono::milliseconds(1)));
    if (!m) continue;
    if (is_state(*m)) r.states.push_back(m->data);
    else if (m->binary) ++r.jpegs;
    else r.texts.push_back(nlohmann::json::parse(m->data));
  }
  return r;
}

int count_type(const Received& r, const std::string& type) {
  int n = 0;
  for (const auto& t : r.texts) n += t["type"] == type;
  return n;
}

double rendered(std::uint16_t port) {
  return metric(http(port, "GET", "/metrics").body, "litstream_frames_rendered_total");
}

double superseded(std::uint16_t port) {
  return metric(http(port, "GET", "/metrics").body,
                "litstream_frames_dropped_total{reason=\"superseded\"}");
}

// A frame state's seq, binary or JSON; nullopt for any other message.
std::optional<double> state_seq(const WsMessage& m) {
  if (is_state(m)) return f64_at(m.data, 8);
  if (m.binary) return std::nullopt;
  const auto j = nlohmann::json::parse(m.data, nullptr, false);
  if (!j.is_object() || j.value("type", "") != "state") return std::nullopt;
  return j["seq"].get<double>();
}

std::optional<nlohmann::json> switch_view(WsClient& ws, const std::string& request) {
  if (!ws.send_text(request)) return std::nullopt;
  return ws.read_type("view", 5s);
}

TEST(ServerBrowserView, StatesReplaceJpegsAndTheRoomRendersNothing) {
  ServerProcess server;
  WsClient ws(server.port(), "/api/rooms/bv/ws");
  ASSERT_TRUE(ws.read_frame(10s)) << "a JPEG viewer first";
  const auto reply = switch_view(ws, R"({"type":"view","render":"browser"})");
  ASSERT_TRUE(reply);
  EXPECT_EQ(*reply,
            (nlohmann::json{{"type", "view"}, {"render", "browser"}, {"format", "binary"}}));
  // A frame drawn or encoding when the switch arrived is still counted when it is done (on a
  // loaded machine, or in a sanitizer build, later than any fixed wait): so the count must first
  // hold still, what was on its way read off the socket meanwhile.
  double before = rendered(server.port());
  for (int i = 0; i < 20; ++i) {
    collect(ws, scaled(300ms));
    const double now = rendered(server.port());
    if (now == before) break;
    before = now;
  }
  // 40 states (at 30 fps, 1.3 s; longer on a loaded machine), and no JPEG among them.
  const Received r =
      collect(ws, scaled(30s), [](const Received& so_far) { return so_far.states.size() >= 40; });
  EXPECT_GE(r.states.size(), 40u);
  EXPECT_EQ(r.jpegs, 0);
  EXPECT_EQ(count_type(r, "frame"), 0);
  EXPECT_EQ(rendered(server.port()), before) << "nothing is drawn for a browser-only room";
  for (std::size_t i = 1; i < r.states.size(); ++i)
    EXPECT_GT(f64_at(r.states[i], 8), f64_at(r.states[i - 1], 8)) << "seq increases";
  ASSERT_FALSE(r.states.empty());
  // The spiral: 31 objects + the marker, less any that cannot show at that moment (an object
  // off-screen is not drawn, docs/scene.md "Drawing less"): N at offset 4, 24 bytes a draw.
  const std::string& last = r.states.back();
  ASSERT_GE(last.size(), 132u);
  const std::size_t draws = static_cast<unsigned char>(last[4]) |
                            (static_cast<std::size_t>(static_cast<unsigned char>(last[5])) << 8);
  EXPECT_EQ(last.size(), 132u + 24u * draws);
  EXPECT_LE(draws, 32u);
  EXPECT_GE(draws, 16u) << "most of the 31 objects are in sight";
  // The stats count what was sent: under a kilobyte a frame.
  const auto stats = ws.read_type("stats", 3s);
  ASSERT_TRUE(stats);
  EXPECT_GT((*stats)["bytes_per_second"].get<double>(), 0.0);
  EXPECT_LT((*stats)["bytes_per_second"].get<double>(), 40000.0);
}

TEST(ServerBrowserView, StatesFollowTheFrameRules) {
  ServerProcess server;
  WsClient ws(server.port(), "/api/rooms/rules/ws");
  ASSERT_TRUE(switch_view(ws, R"({"type":"view","render":"browser"})"));
  ASSERT_TRUE(ws.send_text(R"({"type":"params","patch":{"animation":{"playing":false}}})"));
  const auto paused = ws.read_type("params", 5s);
  ASSERT_TRUE(paused);
  const double version = (*paused)["version"];
  // the state of the change (any before it first), however late it comes; then nothing
  const Received pause = collect(ws, scaled(30s), [version](const Received& r) {
    return !r.states.empty() && f64_at(r.states.back(), 16) >= version;
  });
  ASSERT_FALSE(pause.states.empty()) << "no state of the pause";
  EXPECT_TRUE(collect(ws, 1500ms).states.empty()) << "paused and unchanged: nothing";

  const auto sent = std::chrono::steady_clock::now();
  ASSERT_TRUE(ws.send_text(R"({"type":"params","patch":{"material":{"shininess":5}}})"));
  std::optional<WsMessage> m;
  while ((m = ws.read(5s)) && !is_state(*m)) {
  }
  ASSERT_TRUE(m) << "a change sends a state at once, even paused";
  EXPECT_EQ(f64_at(m->data, 16), version + 1);
  // "at once": not on the next tick of an animation that is paused; a loaded machine, or a
  // sanitizer build, may take its time
  EXPECT_LT(std::chrono::steady_clock::now() - sent, scaled(1s));
}

TEST(ServerBrowserView, JsonStatesAndSwitchingBack) {
  ServerProcess server;
  WsClient ws(server.port(), "/api/rooms/json/ws");
  const auto reply = switch_view(ws, R"({"type":"view","render":"browser","format":"json"})");
  ASSERT_TRUE(reply);
  EXPECT_EQ((*reply)["format"], "json");
  const auto state = ws.read_type("state", 5s);
  ASSERT_TRUE(state);
  // The spiral's 31 objects and the marker, less those too small to show at that moment.
  const auto& draws = (*state)["draws"];
  EXPECT_GE(draws.size(), 28u);
  EXPECT_LE(draws.size(), 32u);
  EXPECT_EQ(std::count_if(draws.begin(), draws.end(),
                          [](const auto& d) { return d["mesh"] == "medium_sphere"; }),
            1);
  EXPECT_EQ(draws.back()["program"], "marker");
  EXPECT_EQ((*state)["draws"][0]["mv"].size(), 16u);
  EXPECT_EQ((*state)["draws"][0]["normal"].size(), 9u);
  EXPECT_EQ((*state)["projection"].size(), 16u);
  EXPECT_EQ((*state)["texture"], "checker");

  const auto back = switch_view(ws, R"({"type":"view","render":"server"})");
  ASSERT_TRUE(back);
  EXPECT_EQ((*back)["format"], "jpeg");
  const auto frame = ws.read_frame(5s);
  ASSERT_TRUE(frame) << "JPEG frames come back at once";
  EXPECT_TRUE(decode_jpeg(frame->jpeg));
  const Received after =
      collect(ws, scaled(30s), [](const Received& so_far) { return so_far.jpegs > 10; });
  EXPECT_EQ(count_type(after, "state"), 0);
  EXPECT_GT(after.jpegs, 10);
}

TEST(ServerBrowserView, ABadViewMessageIsAnErrorAndChangesNothing) {
  ServerProcess server;
  WsClient ws(server.port(), "/api/rooms/badview/ws");
  ASSERT_TRUE(ws.read_frame(10s));
  for (const auto& [message, path] : std::vector<std::pair<std::string, std::string>>{
           {R"({"type":"view"})", "/render"},
           {R"({"type":"view","render":"gpu"})", "/render"},
           {R"({"type":"view","render":7})", "/render"},
           {R"({"type":"view","render":"browser","format":"png"})", "/format"},
           {R"({"type":"view","render":"server","format":"json"})", "/format"}}) {
    ASSERT_TRUE(ws.send_text(message));
    const auto e = ws.read_type("error", 5s);
    ASSERT_TRUE(e) << message;
    EXPECT_EQ((*e)["path"], path) << message;
  }
  EXPECT_TRUE(ws.read_frame(5s)) << "still a JPEG viewer";
  EXPECT_FALSE(ws.closed());
}

// The healthy viewer's pace is measured against a control: a healthy viewer of a second
// server, the same room, read in the same window (a loaded machine slows both alike).
TEST(ServerBrowserView, AStalledViewerHoldsOnePendingStateAndDoesNotSlowAHealthyOne) {
  // A ping a minute: the stalled viewer, which answers none, stays for the whole check (at the
  // default 2 s it is closed after 6; viewers_test.cpp checks that).
  ServerProcess server({"--ping-interval", "60"});
  ServerProcess control({"--ping-interval", "60"});
  const int fps = 30;
  for (const auto port : {server.port(), control.port()}) {
    const auto patched = http(port, "PATCH", "/api/rooms/stall/params", R"({"stream":{"fps":30}})",
                              {{"Content-Type", "application/merge-patch+json"}});
    ASSERT_EQ(patched.status, 200) << patched.body;
  }
  // The stalled viewer stops reading, with a 4 KiB receive buffer. It asks for JSON states
  // (some 16 kB each; a binary one is 900 B): the socket buffers between the two ends (some
  // MiB on loopback) then fill in seconds, not minutes, and from then on every new state finds
  // the last one still pending.
  WsClient stalled(server.port(), "/api/rooms/stall/ws", 4096);
  ASSERT_TRUE(switch_view(stalled, R"({"type":"view","render":"browser","format":"json"})"));
  WsClient healthy(server.port(), "/api/rooms/stall/ws");
  ASSERT_TRUE(switch_view(healthy, R"({"type":"view","render":"browser"})"));
  WsClient reference(control.port(), "/api/rooms/stall/ws");
  ASSERT_TRUE(switch_view(reference, R"({"type":"view","render":"browser"})"));
  const double base = superseded(server.port());

  // Until the stalled socket is full: states are being replaced, two seconds' worth.
  ASSERT_TRUE(wait_until(
      [&] {
        count_together({&healthy, &reference}, is_frame_state, 1, 1000000, 500ms);
        return superseded(server.port()) >= base + 2 * fps;
      },
      scaled(30s), 0ms))
      << "the stalled viewer's states were never replaced";

  // While it stays stalled, the healthy viewer keeps the control's pace, and every state made
  // meanwhile replaces the stalled viewer's pending one: one dropped per state, no queue.
  const std::size_t rss0 = server.rss_kib();
  const double dropped0 = superseded(server.port());
  const Counted window =
      count_together({&healthy, &reference}, is_frame_state, 1, 3 * fps, scaled(30s));
  const double dropped1 = superseded(server.port());
  const std::size_t rss1 = server.rss_kib();
  expect_keeps_pace(window, 3 * fps, "states");
  const int got = window.counts[0];
  EXPECT_GE(dropped1 - dropped0, 0.8 * got - 3) << "states made while it was stalled: " << got;
  EXPECT_LT(rss1, rss0 + 8 * 1024)
      << "server memory grew from " << rss0 << " to " << rss1 << " KiB";
  // The healthy viewer's newest state: the resumed one must catch up with it.
  double live = 0.0;
  read_until_counted(healthy, is_frame_state, 1, scaled(10s), [&live](const WsMessage& m) {
    if (is_state(m)) live = f64_at(m.data, 8);
  });
  ASSERT_GT(live, 0.0) << "the healthy viewer stopped getting states";

  // Resumed: what the socket buffers held, then at once the newest state (at least as recent
  // as the healthy viewer's last), not every state of the stall one by one.
  std::vector<double> seqs;
  const auto resume_end = std::chrono::steady_clock::now() + scaled(10s);
  while ((seqs.empty() || seqs.back() < live) && std::chrono::steady_clock::now() < resume_end) {
    const auto m = stalled.read(scaled(5s));
    if (!m) break;
    if (const auto seq = state_seq(*m)) seqs.push_back(*seq);
  }
  ASSERT_FALSE(seqs.empty());
  EXPECT_GE(seqs.back(), live) << "after " << seqs.size() << " states";
  double jump = 0.0;
  for (std::size_t i = 1; i < seqs.size(); ++i) {
    EXPECT_GT(seqs[i], seqs[i - 1]) << "seq increases";
    jump = std::max(jump, seqs[i] - seqs[i - 1]);
  }
  EXPECT_GE(jump, fps) << "the states of the stall were dropped, not queued: from seq "
                       << seqs.front() << " to " << seqs.back() << " in " << seqs.size()
                       << " states";
  // Live again, and its own stats count what it missed.
  const auto stats = stalled.read_type("stats", scaled(3s));
  ASSERT_TRUE(stats);
  EXPECT_GE((*stats)["frames_dropped"].get<double>(), 2 * fps);
  const auto is_any_state = [](const WsMessage& m) { return state_seq(m).has_value(); };
  EXPECT_EQ(read_until_counted(stalled, is_any_state, fps, scaled(30s)), fps)
      << "the resumed viewer gets states again";
  EXPECT_FALSE(healthy.closed());
}

std::string file_text(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

TEST(ServerBrowserView, TexturesSchemaAndMeshesForThePage) {
  ServerProcess server;
  const auto checker = http(server.port(), "GET", "/textures/checker");
  ASSERT_EQ(checker.status, 200) << checker.body;
  EXPECT_EQ(checker.header("content-type"), "image/png");
  const auto png = decode_png(checker.body);
  ASSERT_TRUE(png);
  EXPECT_GT(png->width, 0);
  const std::string etag = checker.header("etag");
  EXPECT_EQ(http(server.port(), "GET", "/textures/checker", "", {{"If-None-Match", etag}}).status,
            304);
  const auto file = http(server.port(), "GET", "/textures/seigaiha");
  ASSERT_EQ(file.status, 200);
  EXPECT_EQ(file.header("content-type"), "image/jpeg");
  EXPECT_EQ(file.body, file_text(LITSTREAM_SOURCE_DIR "/textures/seigaiha.jpg")) << "as it is";
  const auto unknown = http(server.port(), "GET", "/textures/nothing");
  EXPECT_EQ(unknown.status, 404);
  EXPECT_NE(unknown.body.find("checker"), std::string::npos) << "names the known ones";
  EXPECT_EQ(http(server.port(), "GET", "/textures/..%2fserver").status, 404);
  EXPECT_EQ(http(server.port(), "POST", "/textures/checker").status, 405);

  const auto schema = http(server.port(), "GET", "/api/schema").json();
  EXPECT_EQ(schema["properties"]["light"]["properties"]["ambient"]["x-uniform"],
            "uAmbientLightColor");
  EXPECT_EQ(schema["properties"]["material"]["properties"]["shininess"]["x-uniform"], "uShininess");
  EXPECT_FALSE(schema["properties"]["model"].contains("x-uniform"));

  const auto glb = http(server.port(), "GET", "/api/scene.glb");  // the spiral
  ASSERT_EQ(glb.status, 200);
  for (const char* mesh : {"\"sphere\"", "\"cube\"", "\"torus\"", "\"small_cube\""})
    EXPECT_NE(glb.body.find(mesh), std::string::npos) << "every mesh, for any model: " << mesh;
}

}  // namespace
}  // namespace litstream::itest
