// Frames through a real server: WebSocket and MJPEG viewers get valid JPEGs of the requested
// size, changes show in the picture and reach every viewer, snapshots are deterministic, a
// paused scene is not re-rendered, rooms drawn by two render threads stay in order, a stalled
// viewer does not slow a healthy one.
#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>
#include <functional>
#include <memory>
#include <sstream>
#include <thread>
#include <vector>

#include "clients.hpp"
#include "server_process.hpp"
#include "timing.hpp"

namespace litstream::itest {
namespace {

const std::vector<std::pair<std::string, std::string>> kMergePatch{
    {"Content-Type", "application/merge-patch+json"}};

int patch(std::uint16_t port, const std::string& room, const std::string& body) {
  const auto r = http(port, "PATCH", "/api/rooms/" + room + "/params", body, kMergePatch);
  EXPECT_EQ(r.status, 200) << r.body;
  return r.status == 200 ? std::stoi(r.header("x-litstream-version")) : -1;
}

double rendered(std::uint16_t port) {
  return metric(http(port, "GET", "/metrics").body, "litstream_frames_rendered_total");
}

TEST(ServerStream, WebSocketFramesAreJpegsOfTheRequestedSize) {
  ServerProcess server;
  const int version = patch(server.port(), "size", R"({"stream":{"width":320,"height":200}})");
  WsClient ws(server.port(), "/api/rooms/size/ws");
  const auto params = ws.read_type("params", 5s);
  ASSERT_TRUE(params);
  EXPECT_EQ((*params)["version"], version);
  EXPECT_EQ((*params)["params"]["stream"]["width"], 320);
  for (int i = 0; i < 5; ++i) {
    const auto f = ws.read_frame(5s);
    ASSERT_TRUE(f) << "frame " << i;
    EXPECT_EQ(f->meta["width"], 320);
    EXPECT_EQ(f->meta["height"], 200);
    EXPECT_EQ(f->meta["version"], version);
    EXPECT_TRUE(f->meta.contains("seq"));
    EXPECT_TRUE(f->meta.contains("time"));
    const auto jpeg = decode_jpeg(f->jpeg);
    ASSERT_TRUE(jpeg) << "not a JPEG";
    EXPECT_EQ(jpeg->width, 320);
    EXPECT_EQ(jpeg->height, 200);
  }
  // the bare path is the room "default", 640x480 by default
  WsClient bare(server.port(), "/ws");
  const auto f = bare.read_frame(5s);
  ASSERT_TRUE(f);
  const auto jpeg = decode_jpeg(f->jpeg);
  ASSERT_TRUE(jpeg);
  EXPECT_EQ(jpeg->width, 640);
  EXPECT_EQ(jpeg->height, 480);
}

TEST(ServerStream, PatchMakesThePictureBrighter) {
  ServerProcess server;
  patch(
      server.port(), "light",
      R"({"light":{"ambient":[0,0,0],"diffuse":[0.1,0.1,0.1]},"stream":{"width":320,"height":240}})");
  WsClient ws(server.port(), "/api/rooms/light/ws");
  const auto dark = ws.read_frame(5s);
  ASSERT_TRUE(dark);
  const double before = decode_jpeg(dark->jpeg).value().mean;
  const int version = patch(server.port(), "light", R"({"light":{"ambient":[1,1,1]}})");
  std::optional<WsClient::Frame> lit;
  for (int i = 0; i < 200; ++i) {
    lit = ws.read_frame(5s);
    ASSERT_TRUE(lit);
    if (lit->meta["version"].get<int>() >= version) break;
  }
  ASSERT_GE(lit->meta["version"].get<int>(), version);
  const double after = decode_jpeg(lit->jpeg).value().mean;
  EXPECT_GT(after, before + 10.0) << "mean brightness " << before << " -> " << after;
}

TEST(ServerStream, WebSocketPatchReachesEveryViewer) {
  ServerProcess server;
  patch(server.port(), "class", R"({"stream":{"width":320,"height":240}})");
  WsClient a(server.port(), "/api/rooms/class/ws");
  WsClient b(server.port(), "/api/rooms/class/ws");
  const auto pa = a.read_type("params", 5s);
  const auto pb = b.read_type("params", 5s);
  ASSERT_TRUE(pa && pb);
  ASSERT_TRUE(a.send_text(R"({"type":"params","patch":{"light":{"specular":[0.25,0.5,0.75]}}})"));
  const int expected = (*pa)["version"].get<int>() + 1;
  for (WsClient* viewer : {&b, &a}) {  // the sender gets the broadcast too
    const auto p = viewer->read_type("params", 5s);
    ASSERT_TRUE(p);
    EXPECT_EQ((*p)["version"], expected);
    EXPECT_DOUBLE_EQ((*p)["params"]["light"]["specular"][1].get<double>(), 0.5);
  }
  // and b sees frames rendered with that version
  bool seen = false;
  for (int i = 0; i < 100 && !seen; ++i) {
    const auto f = b.read_frame(5s);
    ASSERT_TRUE(f);
    seen = f->meta["version"].get<int>() >= expected;
  }
  EXPECT_TRUE(seen);
  EXPECT_DOUBLE_EQ(http(server.port(), "GET", "/api/rooms/class/params")
                       .json()["light"]["specular"][2]
                       .get<double>(),
                   0.75);
}

TEST(ServerStream, MjpegStreamHasJpegParts) {
  ServerProcess server;
  patch(server.port(), "mj", R"({"stream":{"width":256,"height":128}})");
  MjpegClient mj(server.port(), "/api/rooms/mj/stream.mjpg");
  ASSERT_EQ(mj.status(), 200);
  EXPECT_EQ(mj.content_type().rfind("multipart/x-mixed-replace", 0), 0u);
  for (int i = 0; i < 4; ++i) {
    const auto part = mj.next_part(5s);
    ASSERT_TRUE(part) << "part " << i;
    const auto jpeg = decode_jpeg(*part);
    ASSERT_TRUE(jpeg);
    EXPECT_EQ(jpeg->width, 256);
    EXPECT_EQ(jpeg->height, 128);
  }
  MjpegClient bare(server.port(), "/stream.mjpg");
  const auto part = bare.next_part(5s);
  ASSERT_TRUE(part);
  EXPECT_TRUE(decode_jpeg(*part));
}

TEST(ServerStream, SnapshotsAreDeterministicAtAGivenTime) {
  ServerProcess server;
  const auto a = http(server.port(), "GET", "/api/frame.jpg?t=1.5");
  const auto b = http(server.port(), "GET", "/api/frame.jpg?t=1.5");
  const auto c = http(server.port(), "GET", "/api/frame.jpg?t=4");
  ASSERT_EQ(a.status, 200);
  ASSERT_EQ(b.status, 200);
  ASSERT_EQ(c.status, 200);
  EXPECT_EQ(a.header("content-type"), "image/jpeg");
  const auto jpeg = decode_jpeg(a.body);
  ASSERT_TRUE(jpeg);
  EXPECT_EQ(jpeg->width, 640);
  EXPECT_EQ(jpeg->height, 480);
  EXPECT_EQ(a.body, b.body);
  EXPECT_NE(a.body, c.body);
  const auto now = http(server.port(), "GET", "/api/rooms/snap/frame.jpg");
  ASSERT_EQ(now.status, 200);
  EXPECT_TRUE(decode_jpeg(now.body));
  const auto bad = http(server.port(), "GET", "/api/frame.jpg?t=soon");
  ASSERT_EQ(bad.status, 400);
  EXPECT_TRUE(bad.json().contains("error"));
  EXPECT_EQ(http(server.port(), "GET", "/api/frame.jpg?t=nan").status, 400);
}

TEST(ServerStream, PngFramesAreTheLosslessPictureOfTheJpegOnes) {
  ServerProcess server;
  const auto png = http(server.port(), "GET", "/api/frame.png?t=1.5");
  ASSERT_EQ(png.status, 200);
  EXPECT_EQ(png.header("content-type"), "image/png");
  EXPECT_EQ(png.header("x-litstream-time"), "1.500000");
  EXPECT_EQ(png.body, http(server.port(), "GET", "/api/frame.png?t=1.5").body);  // deterministic
  const auto decoded = decode_png(png.body);
  ASSERT_TRUE(decoded);
  EXPECT_EQ(decoded->width, 640);
  EXPECT_EQ(decoded->height, 480);
  // Same picture as the JPEG of that time: the mean brightness agrees within JPEG's error.
  double sum = 0.0;
  for (std::size_t i = 0; i < decoded->pixels.size(); i += 4)
    sum += decoded->pixels[i] + decoded->pixels[i + 1] + decoded->pixels[i + 2];
  const double png_mean = sum / (3.0 * decoded->width * decoded->height);
  const auto jpeg = decode_jpeg(http(server.port(), "GET", "/api/frame.jpg?t=1.5").body);
  ASSERT_TRUE(jpeg);
  EXPECT_NEAR(png_mean, jpeg->mean, 1.5);
  // Top row first: the top of the picture is background, not the scene's lower half.
  const auto& bg = decoded->pixels;
  EXPECT_LT(bg[0] + bg[1] + bg[2], 3 * 40);
  EXPECT_EQ(bg[3], 255);
  const auto room = http(server.port(), "GET", "/api/rooms/png-room/frame.png");
  ASSERT_EQ(room.status, 200);
  EXPECT_TRUE(decode_png(room.body));
}

TEST(ServerStream, ShadersAreServedAsTheyAre) {
  ServerProcess server;
  for (const char* file :
       {"scene.vert", "scene.frag", "lighting.glsl", "marker.vert", "marker.frag"}) {
    std::ifstream in(std::string(LITSTREAM_SOURCE_DIR) + "/shaders/" + file, std::ios::binary);
    std::ostringstream text;
    text << in.rdbuf();
    const auto r = http(server.port(), "GET", std::string("/shaders/") + file);
    ASSERT_EQ(r.status, 200) << file;
    EXPECT_EQ(r.body, text.str()) << file;
    EXPECT_EQ(r.header("content-type"), "text/plain; charset=utf-8") << file;
  }
  EXPECT_EQ(http(server.port(), "GET", "/shaders/none.glsl").status, 404);
  EXPECT_EQ(http(server.port(), "GET", "/shaders/%2e%2e/CMakeLists.txt").status, 400);
}

TEST(ServerStream, PausedAndUnchangedIsNotRerendered) {
  ServerProcess server;
  const int version =
      patch(server.port(), "still",
            R"({"animation":{"playing":false},"stream":{"width":320,"height":240}})");
  WsClient ws(server.port(), "/api/rooms/still/ws");
  const auto first = ws.read_frame(5s);
  ASSERT_TRUE(first);
  EXPECT_EQ(first->meta["version"], version);
  std::this_thread::sleep_for(300ms);
  const double r0 = rendered(server.port());
  std::this_thread::sleep_for(1000ms);
  const double r1 = rendered(server.port());
  EXPECT_EQ(r0, r1) << "a paused, unchanged room was re-rendered";
  EXPECT_FALSE(ws.read_frame(200ms)) << "a paused room kept sending frames";
  // a new viewer still gets the current frame at once, without a render
  WsClient late(server.port(), "/api/rooms/still/ws");
  const auto current = late.read_frame(scaled(10s));
  ASSERT_TRUE(current);
  EXPECT_EQ(current->meta["seq"], first->meta["seq"]);
  EXPECT_EQ(rendered(server.port()), r1);
  // a change renders once, at once
  const int v2 = patch(server.port(), "still", R"({"light":{"ambient":[0.5,0.5,0.5]}})");
  const auto changed = ws.read_frame(scaled(10s));
  ASSERT_TRUE(changed);
  EXPECT_EQ(changed->meta["version"], v2);
  std::this_thread::sleep_for(500ms);
  EXPECT_EQ(rendered(server.port()), r1 + 1);
  // the animation time did not move while paused
  EXPECT_DOUBLE_EQ(changed->meta["time"].get<double>(), first->meta["time"].get<double>());
}

// On llvmpipe with two cores a second render thread draws beside the first
// (renderer_lifecycle.cpp); rooms still get every frame in order, none dropped as stale.
// One encoder: with two, a frame whose encode is slow can finish after the room's next one and
// is then dropped as stale by design (seen once under TSan); with one, frames leave the
// encoder in the order the render threads handed them over, so a stale drop could only come
// from the render threads.
TEST(ServerStream, RoomsDrawnByTwoRenderThreadsStreamInOrder) {
  ServerProcess server({"--encoders", "1"});
  const auto port = server.port();
  const auto gl = http(port, "GET", "/healthz").json().value("gl_renderer", "");
  const int want =
      gl.find("llvmpipe") != std::string::npos && std::thread::hardware_concurrency() >= 2 ? 2 : 1;
  int threads = 0;
  for (const auto until = std::chrono::steady_clock::now() + scaled(5s);
       threads != want && std::chrono::steady_clock::now() < until;
       std::this_thread::sleep_for(50ms))
    threads = http(port, "GET", "/healthz").json()["renderer"].value("render_threads", 0);
  ASSERT_EQ(threads, want) << gl;

  constexpr int kRooms = 6;
  std::vector<std::unique_ptr<WsClient>> viewers;
  for (int i = 0; i < kRooms; ++i) {
    const std::string room = "order-" + std::to_string(i);
    patch(port, room, R"({"stream":{"width":160,"height":120,"fps":60}})");
    viewers.push_back(std::make_unique<WsClient>(port, "/api/rooms/" + room + "/ws"));
  }
  // 20 frames a room for the order check, however long a loaded machine takes to draw them
  // (one encoder under TSan made 6 a room in 2 s in a loaded full run).
  constexpr std::size_t kFrames = 20;
  std::vector<std::vector<std::uint64_t>> seqs(kRooms);
  const auto all_have = [&seqs](std::size_t n) {
    return std::all_of(seqs.begin(), seqs.end(), [n](const auto& s) { return s.size() >= n; });
  };
  for (const auto until = std::chrono::steady_clock::now() + scaled(30s);
       !all_have(kFrames) && std::chrono::steady_clock::now() < until;) {
    for (int i = 0; i < kRooms; ++i) {
      const auto f = viewers[std::size_t(i)]->read_frame(scaled(10s));
      ASSERT_TRUE(f) << "room " << i << " stopped";
      ASSERT_TRUE(decode_jpeg(f->jpeg)) << "room " << i;
      seqs[std::size_t(i)].push_back(f->meta["seq"].get<std::uint64_t>());
    }
  }
  for (int i = 0; i < kRooms; ++i) {
    const auto& s = seqs[std::size_t(i)];
    EXPECT_GE(s.size(), kFrames) << "room " << i;
    EXPECT_EQ(std::adjacent_find(s.begin(), s.end(), std::greater_equal<>()), s.end())
        << "room " << i << ": frames out of order";
  }
  EXPECT_EQ(metric(http(port, "GET", "/metrics").body,
                   "litstream_frames_dropped_total{reason=\"stale\"}"),
            0.0);

  ServerProcess one({"--render-threads", "1"});
  EXPECT_EQ(http(one.port(), "GET", "/healthz").json()["renderer"].value("render_threads", 0), 1);
}

// A healthy viewer of a room with a stalled viewer keeps the pace of a control: a healthy
// viewer of a second server, the same room, read in the same window. Both servers share the
// machine, so a loaded machine slows both alike, while a stall that held up the room, its
// render loop or its encoders would slow only the first.
TEST(ServerStream, StalledViewerDoesNotSlowAHealthyOne) {
  // A ping a minute: the stalled viewer, which answers none, stays for the whole check (at the
  // default 2 s it is closed after 6; viewers_test.cpp checks that).
  ServerProcess server({"--ping-interval", "60"});
  ServerProcess control({"--ping-interval", "60"});
  const int fps = 20;
  const std::string room = R"({"stream":{"width":640,"height":480,"fps":20,"quality":95}})";
  patch(server.port(), "mixed", room);
  patch(control.port(), "mixed", room);
  // The stalled viewer never reads, with a small receive buffer: its socket fills at once.
  WsClient stalled(server.port(), "/api/rooms/mixed/ws", 4096);
  WsClient healthy(server.port(), "/api/rooms/mixed/ws");
  WsClient reference(control.port(), "/api/rooms/mixed/ws");
  ASSERT_TRUE(healthy.read_frame(scaled(10s)));
  ASSERT_TRUE(reference.read_frame(scaled(10s)));
  // Until the stalled socket is full (the kernel buffers some MiB): its frames are being
  // replaced. Both healthy viewers read meanwhile.
  const auto superseded = [&] {
    return metric(http(server.port(), "GET", "/metrics").body,
                  "litstream_frames_dropped_total{reason=\"superseded\"}");
  };
  ASSERT_TRUE(wait_until(
      [&] {
        count_together({&healthy, &reference}, is_jpeg, 1, 1000000, 200ms);
        return superseded() > 10.0;
      },
      scaled(60s), 0ms))
      << "the stalled viewer's frames were never replaced: " << superseded();

  // One window first: the stalled viewer's link steps down to a lighter tier meanwhile, and the
  // room's encoders for that tier are made once. What is measured after it is growth over time.
  count_together({&healthy, &reference}, is_jpeg, 1, 3 * fps, scaled(30s));
  const std::size_t rss0 = server.rss_kib();
  const Counted window = count_together({&healthy, &reference}, is_jpeg, 1, 3 * fps, scaled(30s));
  expect_keeps_pace(window, 3 * fps, "frames");
  const std::size_t rss1 = server.rss_kib();
  EXPECT_LT(rss1, rss0 + 20 * 1024)
      << "server memory grew from " << rss0 << " to " << rss1 << " KiB";
}

}  // namespace
}  // namespace litstream::itest
