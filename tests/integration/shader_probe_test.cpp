// A student's shader must never hurt anyone else (docs/reliability.md, "A student's shader"),
// through a real server: what passes the checker is compiled and drawn first in a child
// process killed at a deadline (`litstream shader-probe`); a shader too costly against the
// lecture's, one whose probe hangs, crashes or runs out of memory is refused with a clear
// 400 while another room keeps its frame rate; and the watchdog puts a room whose frames take
// far too long back on the lecture's shader, telling its viewers why.
#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <future>
#include <memory>
#include <mutex>
#include <thread>

#include "clients.hpp"
#include "server_process.hpp"
#include "shader/probe_child.hpp"
#include "timing.hpp"

namespace litstream::itest {
namespace {

using Headers = std::vector<std::pair<std::string, std::string>>;
using nlohmann::json;

const Headers kJson{{"Content-Type", "application/json"}};

std::string lighting(const std::string& body, const std::string& globals = "") {
  return "precision highp float;\nuniform vec3 uAmbientLightColor;\n" + globals +
         "vec3 lightWeighting(vec3 positionEye, vec3 normalEye) {\n" + body + "\n}\n";
}

// Legal (64 runs of a loop; the checker allows 64) and many times the lecture's cost: each
// run is transcendental functions on three components, `rounds` times over.
// `rounds` of transcendental functions, 64 times: three are many times the lecture's cost in a
// sanitizer build too (whose own code adds the same to both programs' frames).
std::string expensive(int rounds = 3) {
  std::string body = "  vec3 c = normalEye;\n  for (int i = 0; i < 64; i++) {\n";
  for (int r = 0; r < rounds; ++r)
    body +=
        "    c = sin(c * 1.7 + vec3(float(i))) * cos(c.yzx * 2.3) + pow(abs(c), vec3(1.3));\n"
        "    c = normalize(c + exp(-c * c)) * inversesqrt(dot(c, c) + 1.0);\n";
  return lighting(body + "  }\n  return uAmbientLightColor + 0.1 * c;");
}

// What once crashed the server (before the checker's array limits): 100,000 vec4 indexed by
// a value that varies per vertex.
const std::string kBigArray = lighting(
    "  int i = int(abs(positionEye.x) * 1000.0);\n"
    "  return uBig[i % 100000].xyz;",
    "uniform vec4 uBig[100000];\n");
const std::string kAmbient = lighting("  return uAmbientLightColor * 0.5;");

HttpResult put_shader(std::uint16_t port, const std::string& room, const std::string& source) {
  return http(port, "PUT", "/api/rooms/" + room + "/shader", json{{"lighting", source}}.dump(),
              kJson, std::chrono::seconds(30));
}

std::string error_of(const HttpResult& r) {
  const json body = json::parse(r.body, nullptr, false);
  return body.is_object() && body.contains("error") ? body["error"].get<std::string>() : r.body;
}

// `ws`'s frames counted beside a control's (a viewer of a second server, where no shader is
// tried) in one window, while `puts` run again and again on another thread (timing.hpp: a
// rate is compared with a control measured beside it, never with an earlier window); and the
// first answer of each put.
struct During {
  Counted window;
  std::vector<HttpResult> first;
};
constexpr int kPaceFrames = 60;  // the control's frames in the window: 2 s at 30 fps
During rate_during(WsClient& ws, WsClient& control,
                   const std::vector<std::function<HttpResult()>>& puts) {
  During d;
  std::atomic<bool> stop{false};
  std::promise<std::vector<HttpResult>> first;
  auto got = first.get_future();
  std::thread putter([&] {
    std::vector<HttpResult> results;
    for (const auto& p : puts) results.push_back(p());
    first.set_value(results);
    while (!stop.load())
      for (const auto& p : puts) p();
  });
  d.window = count_together({&ws, &control}, is_jpeg, 1, kPaceFrames, scaled(30s));
  stop = true;
  putter.join();
  d.first = got.get();
  return d;
}

void expect_rate_kept(const During& d) { expect_keeps_pace(d.window, kPaceFrames, "frames"); }

// A server with one watched room, the control of rate_during.
struct Control {
  ServerProcess server;
  WsClient viewer{server.port(), "/api/rooms/control/ws"};
};

TEST(ShaderProbe, ExpensiveAndHostileShadersAreRefusedWhileAnotherRoomKeepsItsRate) {
  ServerProcess server;
  const auto port = server.port();
  WsClient other(port, "/api/rooms/other/ws");
  ASSERT_TRUE(other.read_frame(10s));
  Control control;
  ASSERT_TRUE(control.viewer.read_frame(10s));
  const auto d = rate_during(other, control.viewer,
                             {[&] { return put_shader(port, "lab", expensive()); },
                              [&] { return put_shader(port, "lab", kBigArray); }});
  ASSERT_EQ(d.first.size(), 2u);
  EXPECT_EQ(d.first[0].status, 400) << d.first[0].body;
  const std::string costly = error_of(d.first[0]);
  EXPECT_NE(costly.find("the shader is too costly: a 64x64 frame took"), std::string::npos)
      << costly;
  EXPECT_NE(costly.find("at most 4x is allowed"), std::string::npos) << costly;
  EXPECT_EQ(d.first[1].status, 400) << d.first[1].body;
  EXPECT_NE(error_of(d.first[1]).find("an array of 100000 elements; at most 256"),
            std::string::npos)
      << d.first[1].body;
  expect_rate_kept(d);
  EXPECT_EQ(http(port, "GET", "/api/rooms/lab/shader").json()["version"], 1) << "nothing applied";
  // The cost check can be set: off, the same shader is applied.
  ServerProcess lenient({"--shader-cost-factor", "0"});
  EXPECT_EQ(put_shader(lenient.port(), "lab", expensive()).status, 200);
}

TEST(ShaderProbe, AProbeThatHangsIsKilledAtItsDeadlineAndTheServerCarriesOn) {
  ServerProcess server({"--shader-probe-timeout", "1"}, {{"LITSTREAM_PROBE_FAULT", "hang"}});
  const auto port = server.port();
  WsClient other(port, "/api/rooms/other/ws");
  ASSERT_TRUE(other.read_frame(10s));
  Control control;
  ASSERT_TRUE(control.viewer.read_frame(10s));
  const auto d =
      rate_during(other, control.viewer, {[&] { return put_shader(port, "lab", kAmbient); }});
  ASSERT_EQ(d.first.size(), 1u);
  EXPECT_EQ(d.first[0].status, 400) << d.first[0].body;
  const std::string why = error_of(d.first[0]);
  EXPECT_NE(why.find("the shader took longer than 1 s to compile and draw a 64x64 probe"),
            std::string::npos)
      << why;
  const json e = d.first[0].json()["errors"][0];
  EXPECT_EQ(e["file"], "lighting");
  EXPECT_EQ(e["line"], 0) << "the file as a whole";
  expect_rate_kept(d);
  EXPECT_EQ(http(port, "GET", "/healthz").status, 200);
  EXPECT_EQ(http(port, "GET", "/api/rooms/lab/shader").json()["version"], 1);
}

TEST(ShaderProbe, AProbeThatCrashesOrRunsOutOfMemoryIsRefusedAndTheServerCarriesOn) {
  // A sanitizer build's probe has no memory limit (shader/probe_child.hpp).
  for (const auto& [fault, says] : std::vector<std::pair<std::string, std::string>>{
           {"crash", "the shader crashed the GL driver in the probe process (signal 11"},
           {"memory", "bad_alloc"}}) {
    SCOPED_TRACE(fault);
    if (fault == "memory" && shader::kSanitizedBuild) continue;
    ServerProcess server({}, {{"LITSTREAM_PROBE_FAULT", fault}});
    const auto port = server.port();
    WsClient other(port, "/api/rooms/other/ws");
    ASSERT_TRUE(other.read_frame(10s));
    const auto r = put_shader(port, "lab", kAmbient);
    EXPECT_EQ(r.status, 400) << r.body;
    EXPECT_NE(error_of(r).find(says), std::string::npos) << r.body;
    EXPECT_TRUE(other.read_frame(10s)) << "the other room still streams";
    EXPECT_EQ(http(port, "GET", "/healthz").status, 200);
    EXPECT_EQ(http(port, "GET", "/api/rooms/lab/shader").json()["version"], 1);
  }  // and each server exits 0 (ServerProcess checks)
}

TEST(ShaderProbe, TheWatchdogPutsARoomWhoseFramesTakeFarTooLongBackOnTheLecturesShader) {
  // With the cost check off, a shader that costs ~100x the lecture's per pixel goes live; its
  // 640x480 per-fragment frames then take far over 4x the room's budget (1/60 s).
  // The rooms are small while the probe runs (so that the busy render threads leave it the
  // CPU it needs: a starved probe is a 503), and the slow room large once it is live.
  ServerProcess server({"--shader-cost-factor", "0"});
  const auto port = server.port();
  const auto patch = [&](const std::string& room, const std::string& body) {
    return http(port, "PATCH", "/api/rooms/" + room + "/params", body, kJson).status;
  };
  const std::string small = R"({"stream":{"width":160,"height":120}})";
  ASSERT_EQ(patch("slow", small), 200);
  ASSERT_EQ(patch("other", small), 200);
  WsClient slow(port, "/api/rooms/slow/ws");
  WsClient other(port, "/api/rooms/other/ws");
  ASSERT_TRUE(slow.read_frame(10s));
  ASSERT_TRUE(other.read_frame(10s));
  const auto put = put_shader(port, "slow", expensive(4));
  ASSERT_EQ(put.status, 200) << put.body;
  const auto applied = slow.read_type("shader", scaled(30s));
  ASSERT_TRUE(applied);
  EXPECT_EQ((*applied)["version"], 2);
  EXPECT_EQ((*applied)["lighting"]["origin"], "room");
  ASSERT_EQ(patch("slow", R"({"shading":"fragment","stream":{"fps":60,"width":640,"height":480}})"),
            200);
  const auto back = slow.read_type("shader", scaled(60s));
  ASSERT_TRUE(back) << "the watchdog never fell back";
  EXPECT_EQ((*back)["version"], 3);
  EXPECT_EQ((*back)["lighting"]["origin"], "lecture");
  const std::string why = (*back).value("fallback", std::string());
  EXPECT_NE(why.find("frames in a row take"), std::string::npos) << *back;
  EXPECT_NE(why.find("the room draws with the lecture's shader again"), std::string::npos) << why;
  const json now = http(port, "GET", "/api/rooms/slow/shader").json();
  EXPECT_EQ(now["lighting"]["origin"], "lecture");
  EXPECT_EQ(now["fallback"], why) << "GET says why too";
  EXPECT_EQ(http(port, "GET", "/api/rooms/slow").json()["shader"]["fallback"], why)
      << "and the room listing (the teacher's tile)";
  EXPECT_TRUE(slow.read_frame(10s)) << "the room streams again, with the lecture's shader";
  EXPECT_TRUE(other.read_frame(10s));
}

TEST(ShaderProbe, AFrameThatHangsInTheDriverPutsTheRoomBackAndEndsTheServerForItsSupervisor) {
  // LITSTREAM_FAULT_INJECT=hang-own-shader: a frame drawn with a room's own shader never
  // returns, as a driver that hangs would do. The other room goes on, drawn by the second
  // render thread, until the monitor saves the room with the lecture's shader and exits.
  ScratchDir dir("shader-hang");
  ServerProcess server({"--state-dir", dir.path.string()},
                       {{"LITSTREAM_FAULT_INJECT", "hang-own-shader"}});
  const auto port = server.port();
  WsClient other(port, "/api/rooms/other/ws");
  WsClient lab(port, "/api/rooms/lab/ws");
  ASSERT_TRUE(other.read_frame(10s));
  ASSERT_TRUE(lab.read_frame(10s));
  // Small, so that one render thread draws it at 30 fps on a loaded machine and in a
  // sanitizer build too: the point is that it goes on while the other thread is stuck.
  ASSERT_EQ(http(port, "PATCH", "/api/rooms/other/params",
                 R"({"stream":{"width":160,"height":120}})", kJson)
                .status,
            200);
  const ServerRate before = server_frame_rate(other, 2.0, scaled(30s));
  const auto start = std::chrono::steady_clock::now();
  ASSERT_EQ(put_shader(port, "lab", kAmbient).status, 200);
  EXPECT_TRUE(lab.read_type("shader", 5s));
  const ServerRate during = server_frame_rate(other, 3.0, scaled(30s));
  EXPECT_GE(during.span, 3.0) << "the other room streams while the lab's frame hangs";
  EXPECT_GE(during.fps, 0.75 * before.fps) << during.fps << " fps, " << before.fps << " before";
  std::printf("the other room: %.1f fps before, %.1f fps while the lab's frame hung\n", before.fps,
              during.fps);
  const auto status = server.wait_exit(scaled(60s));
  ASSERT_TRUE(status) << "the server never ended";
  EXPECT_EQ(*status, 4);
  const auto took = std::chrono::steady_clock::now() - start;
  EXPECT_GE(took, 10s) << "the hang limit is 10 s";
  ServerProcess again({"--state-dir", dir.path.string()});
  const json restored = http(again.port(), "GET", "/api/rooms/lab/shader").json();
  EXPECT_EQ(restored["lighting"]["origin"], "lecture") << "the hung shader is not restored";
  EXPECT_EQ(restored["version"], 3);
  WsClient back(again.port(), "/api/rooms/lab/ws");
  EXPECT_TRUE(back.read_frame(10s));
}

}  // namespace
}  // namespace litstream::itest
