// WebSocket errors and shutdown on a real server: a bad message gets an error message and the
// connection stays usable; an oversized one is closed with 1009; SIGTERM closes every viewer
// with a close frame (one not reading too, JPEG or browser-drawn) and exits 0 within 2 s.
#include <gtest/gtest.h>

#include "clients.hpp"
#include "server_process.hpp"
#include "timing.hpp"

namespace litstream::itest {
namespace {

TEST(ServerWebSocket, BadMessagesGetAnErrorAndTheConnectionStaysOpen) {
  ServerProcess server;
  WsClient ws(server.port(), "/api/rooms/errs/ws");
  const auto params = ws.read_type("params", 5s);
  ASSERT_TRUE(params);
  const int version = (*params)["version"];

  ASSERT_TRUE(ws.send_text("this is not json"));
  auto e = ws.read_type("error", 5s);
  ASSERT_TRUE(e);
  EXPECT_FALSE((*e)["error"].get<std::string>().empty());
  EXPECT_TRUE(e->contains("path"));

  ASSERT_TRUE(ws.send_text(R"({"type":"params","patch":{"light":{"ambient":[0.5,7,0.5]}}})"));
  e = ws.read_type("error", 5s);
  ASSERT_TRUE(e);
  EXPECT_EQ((*e)["path"].get<std::string>().rfind("/light/ambient", 0), 0u) << e->dump();

  ASSERT_TRUE(ws.send_text(R"({"type":"dance"})"));
  e = ws.read_type("error", 5s);
  ASSERT_TRUE(e);
  EXPECT_EQ((*e)["path"], "/type");

  ASSERT_TRUE(ws.send_text(R"({"type":"params"})"));
  e = ws.read_type("error", 5s);
  ASSERT_TRUE(e);
  EXPECT_EQ((*e)["path"], "/patch");

  // nothing was applied, and the connection still works
  EXPECT_DOUBLE_EQ(http(server.port(), "GET", "/api/rooms/errs/params")
                       .json()["light"]["ambient"][0]
                       .get<double>(),
                   0.2);
  ASSERT_TRUE(ws.send_text(R"({"type":"params","patch":{"light":{"ambient":[0.5,0.5,0.5]}}})"));
  const auto p = ws.read_type("params", 5s);
  ASSERT_TRUE(p);
  EXPECT_EQ((*p)["version"], version + 1);
  EXPECT_FALSE(ws.closed());
}

// Each message goes out as one WebSocket frame, so a frame costs the server one gathered
// write per message (a fragmented 32 KiB JPEG took 8 frames and 8 system calls).
TEST(ServerWebSocket, EveryMessageIsOneUnfragmentedFrame) {
  ServerProcess server;
  const auto frames = ws_frame_headers(server.port(), "/ws", 12, 10s);
  ASSERT_EQ(frames.size(), 12u);
  int jpegs = 0;
  for (const auto& f : frames) {
    EXPECT_TRUE(f.fin) << "opcode " << f.opcode << ", " << f.length << " bytes";
    EXPECT_NE(f.opcode, 0) << "a continuation frame";
    if (f.opcode == 2) {
      ++jpegs;
      EXPECT_GT(f.length, 8192u) << "a whole 640x480 JPEG in this frame";
    }
  }
  EXPECT_GE(jpegs, 4);
}

TEST(ServerWebSocket, StatsArriveOnceASecond) {
  ServerProcess server;
  WsClient ws(server.port(), "/api/rooms/stats/ws");
  const auto s = ws.read_type("stats", 3s);
  ASSERT_TRUE(s);
  EXPECT_TRUE(s->contains("fps"));
  EXPECT_TRUE(s->contains("bytes_per_second"));
  EXPECT_EQ((*s)["viewers"], 1);
}

TEST(ServerWebSocket, OversizedMessageIsClosedWith1009) {
  ServerProcess server;
  WsClient ws(server.port(), "/ws");
  ASSERT_TRUE(ws.read_type("params", 5s));
  const std::string big =
      R"({"type":"params","patch":{"shading":")" + std::string(80 * 1024, 'x') + "\"}}";
  ws.send_text(big);
  for (int i = 0; i < 1000 && !ws.closed(); ++i) ws.read(5s);
  ASSERT_TRUE(ws.closed());
  EXPECT_EQ(ws.close_code(), 1009);
  EXPECT_EQ(http(server.port(), "GET", "/healthz").status, 200);
}

// A browser sends a message as one frame, so most of an oversized one is still unread when
// the server refuses it: the server must read it away before closing, or the kernel resets the
// connection and the browser loses the close frame (it would see 1006, not 1009).
TEST(ServerWebSocket, OversizedMessageInOneFrameIsClosedWith1009) {
  ServerProcess server;
  const std::string big =
      R"({"type":"params","patch":{"shading":")" + std::string(200 * 1024, 'x') + "\"}}";
  for (int i = 0; i < 5; ++i)
    EXPECT_EQ(ws_close_code_after_one_frame(server.port(), "/ws", 1, big, 10s), 1009)
        << "try " << i;
  EXPECT_EQ(http(server.port(), "GET", "/healthz").status, 200);
}

// After its close frame the server reads what the peer still sends (above), but for 5 s at
// most: a peer that goes on sending the rest of an oversized message (a piece every 50 ms,
// never the end of it) is cut off then, not read forever, and not at once either.
TEST(ServerWebSocket, APeerThatGoesOnSendingAfterTheCloseIsCutOffAfter5s) {
  ServerProcess server;
  const CpuPressure pressure;
  const auto took = ws_seconds_sending_after_close(server.port(), "/ws", 1u << 20, scaled(20s));
  ASSERT_TRUE(took) << "still connected after " << scaled(20s).count() << " ms";
  EXPECT_GE(*took, 4.5);
  // The 5 s timer, and the moment it takes a loaded machine to act on it.
  EXPECT_LE(*took, 5.0 + 2.0 * slowdown()) << pressure.describe();
  EXPECT_EQ(http(server.port(), "GET", "/healthz").status, 200);
}

TEST(ServerWebSocket, ViewersOverTheLimitAreRefusedWith503) {
  ServerProcess server({"--max-viewers", "1"});
  WsClient first(server.port(), "/ws");
  ASSERT_TRUE(first.read_type("params", 5s));
  EXPECT_THROW(WsClient(server.port(), "/ws"), std::runtime_error);
  const auto mjpeg = http(server.port(), "GET", "/stream.mjpg", "", {}, 3s);
  EXPECT_EQ(mjpeg.status, 503);
  EXPECT_TRUE(mjpeg.json().contains("error"));
  EXPECT_GE(metric(http(server.port(), "GET", "/metrics").body,
                   "litstream_refused_total{limit=\"max_viewers\"}"),
            2.0);
  EXPECT_TRUE(first.read_frame(5s));  // the admitted viewer is unaffected
}

// The server waits at most 1 s for viewers' closing handshakes (server.cpp), so with viewers
// attached it stops within 2 s of work: measured against a control server without viewers
// stopped at the same moment, which takes what the machine needs to stop a server now (about
// 130 ms on a quiet machine, seconds under a sanitizer beside a build).
TEST(ServerWebSocket, SigtermClosesViewersAndExitsZeroWithin2s) {
  ServerProcess server;
  ServerProcess control;
  WsClient a(server.port(), "/ws");
  WsClient b(server.port(), "/api/rooms/other/ws");
  MjpegClient mj(server.port(), "/stream.mjpg");
  ASSERT_TRUE(a.read_frame(5s));
  ASSERT_TRUE(b.read_frame(5s));
  ASSERT_TRUE(mj.next_part(5s));
  const CpuPressure pressure;
  server.send_sigterm();
  control.send_sigterm();
  std::chrono::milliseconds took{0}, control_took{0};
  EXPECT_EQ(server.wait_stopped(stop_limit(), &took), 0);
  EXPECT_EQ(control.wait_stopped(stop_limit(), &control_took), 0);
  EXPECT_LT(took, control_took + 2000ms)
      << "with viewers it took " << took.count() << " ms to stop, without " << control_took.count()
      << " ms (at most 2 s more expected); " << pressure.describe();
  for (WsClient* ws : {&a, &b}) {
    for (int i = 0; i < 10000 && !ws->closed(); ++i) ws->read(2s);
    EXPECT_TRUE(ws->closed());
    EXPECT_EQ(ws->close_code(), 1001);  // going away, from the server's close frame
  }
}

// A viewer that is not reading when the server stops (a phone whose page is in the background)
// still gets the close frame after the frame being written to it: the 16 kB limit on its
// unsent bytes (net/viewer_link.hpp) is lifted at the close, so the kernel takes the rest.
TEST(ServerWebSocket, SigtermClosesAViewerThatIsNotReadingWithACloseFrame) {
  ServerProcess server;
  WsClient idle(server.port(), "/ws", 4096);
  ASSERT_TRUE(idle.read_frame(5s));
  std::this_thread::sleep_for(1s);  // frames fill its 4 KiB and the server's 16 kB: a write waits
  server.send_sigterm();
  EXPECT_EQ(server.wait_stopped(stop_limit()), 0);
  for (int i = 0; i < 10000 && !idle.closed(); ++i) idle.read(2s);
  EXPECT_TRUE(idle.closed());
  EXPECT_EQ(idle.close_code(), 1001);
}

// The same for a viewer drawing in the browser: its frame states go out through write_now
// (ws/stream.hpp), so the write that waits on it may be the raw rest of one that its socket
// took part of, and the close frame must follow that rest, not cut into it.
TEST(ServerWebSocket, SigtermClosesABrowserViewerThatIsNotReadingWithACloseFrame) {
  ServerProcess server;
  WsClient idle(server.port(), "/ws", 4096);
  ASSERT_TRUE(idle.send_text(R"({"type":"view","render":"browser"})"));
  ASSERT_TRUE(idle.read_type("view", 5s));
  std::this_thread::sleep_for(1500ms);  // 30 states/s of ~900 B fill its 4 KiB and the 16 kB
  server.send_sigterm();
  EXPECT_EQ(server.wait_stopped(stop_limit()), 0);
  for (int i = 0; i < 10000 && !idle.closed(); ++i) idle.read(2s);
  EXPECT_TRUE(idle.closed());
  EXPECT_EQ(idle.close_code(), 1001);
}

}  // namespace
}  // namespace litstream::itest
