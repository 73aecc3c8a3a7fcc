// A room's own shader through a real server (docs/api.md, "A room's own shader"): GET, PUT of
// good and bad sources with errors at the student's own lines, the last good shader kept,
// DELETE, the picture it draws, the token and the lock, the "shader" WebSocket message, and
// the state saved across a restart and checked again there.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>

#include "clients.hpp"
#include "server_process.hpp"
#include "shader_sources.hpp"
#include "timing.hpp"

namespace litstream::itest {
namespace {

namespace fs = std::filesystem;
using Headers = std::vector<std::pair<std::string, std::string>>;
using nlohmann::json;

const Headers kJson{{"Content-Type", "application/json"}};
const std::string kAdmin = "teacher-Admin-5d2e8a";

Headers bearer(const std::string& token) {
  Headers h = kJson;
  h.emplace_back("Authorization", "Bearer " + token);
  return h;
}

// Makes `room` in a server in admin mode, writable with `token` only.
bool protected_room(std::uint16_t port, const std::string& room, const std::string& token) {
  return http(port, "POST", "/api/rooms", json{{"name", room}, {"token", token}}.dump(),
              bearer(kAdmin))
             .status == 201;
}

HttpResult put(std::uint16_t port, const std::string& target, const json& body,
               const Headers& headers = kJson) {
  return http(port, "PUT", target, body.dump(), headers);
}

Rgba frame_png(std::uint16_t port, const std::string& room = "default") {
  const auto r = http(port, "GET", "/api/rooms/" + room + "/frame.png?t=1.5");
  EXPECT_EQ(r.status, 200) << r.body;
  auto png = decode_png(r.body);
  EXPECT_TRUE(png);
  return png ? *png : Rgba{};
}

// The mean over the picture of the brightest channel: how much light there is.
double brightness(const Rgba& p) {
  double sum = 0.0;
  for (std::size_t i = 0; i + 3 < p.pixels.size(); i += 4)
    sum += std::max({p.pixels[i], p.pixels[i + 1], p.pixels[i + 2]});
  return p.pixels.empty() ? 0.0 : sum / double(p.pixels.size() / 4);
}

TEST(Shader, GetShowsTheLecturesFiles) {
  ServerProcess server;
  for (const std::string target : {"/api/shader", "/api/rooms/default/shader"}) {
    const auto r = http(server.port(), "GET", target);
    ASSERT_EQ(r.status, 200) << r.body;
    const json doc = r.json();
    EXPECT_EQ(doc["version"], 1);
    EXPECT_EQ(doc["lighting"]["origin"], "lecture");
    EXPECT_EQ(doc["lighting"]["source"], lecture_file("lighting.glsl"));
    EXPECT_EQ(doc["deform"]["origin"], "lecture");
    EXPECT_EQ(doc["deform"]["source"], lecture_file("deform.glsl"));
  }
  EXPECT_EQ(http(server.port(), "PATCH", "/api/shader", "{}", kJson).status, 405);
  EXPECT_EQ(http(server.port(), "GET", "/api/rooms/Bad_Name/shader").status, 400);
}

TEST(Shader, AGoodShaderChangesThePictureAndDeleteBringsTheLecturesBack) {
  ServerProcess server;
  const auto port = server.port();
  const Rgba lecture = frame_png(port);
  const auto r = put(port, "/api/shader", {{"lighting", kAmbient}});
  ASSERT_EQ(r.status, 200) << r.body;
  EXPECT_EQ(r.json()["version"], 2);
  EXPECT_EQ(r.json()["lighting"]["origin"], "room");
  EXPECT_EQ(r.json()["lighting"]["source"], kAmbient);
  EXPECT_EQ(r.json()["deform"]["origin"], "lecture");
  const Rgba ambient = frame_png(port);
  ASSERT_EQ(ambient.pixels.size(), lecture.pixels.size());
  // Without diffuse and specular light the scene is much darker (ambient 0.2 of the texel).
  EXPECT_LT(brightness(ambient), 0.6 * brightness(lecture))
      << brightness(ambient) << " vs " << brightness(lecture);
  const auto d = http(port, "DELETE", "/api/shader");
  ASSERT_EQ(d.status, 200) << d.body;
  EXPECT_EQ(d.json()["version"], 3);
  EXPECT_EQ(d.json()["lighting"]["origin"], "lecture");
  EXPECT_EQ(frame_png(port).pixels, lecture.pixels) << "the lecture's pixels, exactly";
}

TEST(Shader, ErrorsAreAtTheStudentsLinesAndTheLastGoodShaderStays) {
  ServerProcess server;
  const auto port = server.port();
  ASSERT_EQ(put(port, "/api/shader", {{"lighting", kAmbient}}).status, 200);
  const Rgba good = frame_png(port);

  const auto bad = put(port, "/api/shader", {{"lighting", kUndeclared}});
  ASSERT_EQ(bad.status, 400) << bad.body;
  const json e = bad.json();
  ASSERT_TRUE(e["errors"].is_array() && !e["errors"].empty()) << bad.body;
  EXPECT_EQ(e["errors"][0]["file"], "lighting");
  EXPECT_EQ(e["errors"][0]["line"], 4);
  EXPECT_EQ(e["errors"][0]["column"], 24);  // "  return positionEye * brightness;"
  EXPECT_NE(e["errors"][0]["message"].get<std::string>().find("brightness"), std::string::npos);
  EXPECT_NE(e["error"].get<std::string>().find("line 4"), std::string::npos) << e["error"];

  // A loop the checker refuses, in deform: its own file and line.
  const std::string loop =
      "void deform(inout vec3 p, inout vec3 n, vec3 t, vec2 c, vec3 w) {\n"
      "  for (int i = 0; i < 100; i++) { p *= 1.001; }\n"
      "}\n";
  const auto loops = put(port, "/api/shader", {{"deform", loop}});
  ASSERT_EQ(loops.status, 400) << loops.body;
  EXPECT_EQ(loops.json()["errors"][0]["file"], "deform");
  EXPECT_EQ(loops.json()["errors"][0]["line"], 2);
  const auto nul = http(port, "PUT", "/api/shader",
                        json{{"lighting", std::string("float a;\n\0", 10)}}.dump(), kJson);
  ASSERT_EQ(nul.status, 400) << nul.body;
  EXPECT_EQ(nul.json()["errors"][0]["line"], 2);

  // Nothing changed: the ambient shader, version 2, draws as before.
  const json now = http(port, "GET", "/api/shader").json();
  EXPECT_EQ(now["version"], 2);
  EXPECT_EQ(now["lighting"]["source"], kAmbient);
  EXPECT_EQ(frame_png(port).pixels, good.pixels);

  // Bodies that are not a shader: 400 or 415, and still nothing changes.
  for (const std::string body : {"{", "[]", "{}", R"({"lighting":1})", R"({"vertex":"x"})"})
    EXPECT_EQ(http(port, "PUT", "/api/shader", body, kJson).status, 400) << body;
  EXPECT_EQ(http(port, "PUT", "/api/shader", json{{"lighting", kAmbient}}.dump()).status, 415);
  EXPECT_EQ(http(port, "GET", "/api/shader").json()["version"], 2);
}

TEST(Shader, WhatOnlyTheDriverRefusesIsToldAsTheStudentsErrorToo) {
  // Recursion passes glslang's compile (it is found at link time, which the checker does not
  // run) and is refused by the GL driver when the render thread builds the variants.
  ServerProcess server;
  const std::string recursive =
      "precision highp float;\n"
      "float r(float x) { return x < 1.0 ? x : r(x - 1.0); }\n"
      "vec3 lightWeighting(vec3 positionEye, vec3 normalEye) {\n"
      "  return vec3(r(3.0));\n"
      "}\n";
  const auto r = put(server.port(), "/api/shader", {{"lighting", recursive}});
  ASSERT_EQ(r.status, 400) << r.body;
  const json e = r.json()["errors"][0];
  EXPECT_EQ(e["file"], "lighting");
  EXPECT_GE(e["line"].get<int>(), 1);
  EXPECT_NE(e["message"].get<std::string>().find("recursion"), std::string::npos) << e;
  EXPECT_EQ(http(server.port(), "GET", "/api/shader").json()["version"], 1);
}

TEST(Shader, AProtectedRoomNeedsItsTokenAndALockedOneTheAdmin) {
  const std::string student = "student-Tok-41a9";
  ServerProcess server({}, {{"LITSTREAM_ADMIN_TOKEN", kAdmin}});
  const auto port = server.port();
  ASSERT_TRUE(protected_room(port, "lab-01", student));
  const std::string target = "/api/rooms/lab-01/shader";
  EXPECT_EQ(http(port, "GET", target).status, 200) << "anyone may read it";
  EXPECT_EQ(put(port, target, {{"lighting", kAmbient}}).status, 401);
  EXPECT_EQ(put(port, target, {{"lighting", kAmbient}}, bearer("wrong-token-xyz")).status, 403);
  EXPECT_EQ(http(port, "DELETE", target).status, 401);
  EXPECT_EQ(http(port, "GET", target).json()["version"], 1);
  ASSERT_EQ(put(port, target, {{"lighting", kAmbient}}, bearer(student)).status, 200);

  ASSERT_EQ(http(port, "POST", "/api/rooms/lab-01/lock", "", bearer(kAdmin)).status, 200);
  EXPECT_EQ(put(port, target, {{"deform", lecture_file("deform.glsl")}}, bearer(student)).status,
            423);
  EXPECT_EQ(http(port, "DELETE", target, "", bearer(student)).status, 423);
  EXPECT_EQ(http(port, "GET", target).json()["version"], 2);
  const auto reset = http(port, "DELETE", target, "", bearer(kAdmin));
  EXPECT_EQ(reset.status, 200) << "the teacher may";
  EXPECT_EQ(reset.json()["lighting"]["origin"], "lecture");
}

TEST(Shader, OtherOriginsAndTheRateLimitApplyAsToTheParameters) {
  // One change a minute: the second PUT comes within it however long the first one's check
  // took on a loaded machine.
  ServerProcess server({"--patch-rate", "0.0167"});
  const auto port = server.port();
  Headers evil = kJson;
  evil.emplace_back("Origin", "http://evil.example");
  EXPECT_EQ(put(port, "/api/shader", {{"lighting", kAmbient}}, evil).status, 403);
  EXPECT_EQ(http(port, "DELETE", "/api/shader", "", evil).status, 403);
  HttpConnection c(port);
  EXPECT_EQ(c.request("PUT", "/api/shader", json{{"lighting", kAmbient}}.dump(), kJson).status,
            200);
  const auto second = c.request("PUT", "/api/shader", json{{"lighting", kAmbient}}.dump(), kJson);
  EXPECT_EQ(second.status, 429);
  EXPECT_FALSE(second.header("retry-after").empty());
  EXPECT_EQ(http(port, "GET", "/api/shader").json()["version"], 2);
}

TEST(Shader, WithoutGlslangAPutIsRefusedWith503AndNothingChanges) {
  ServerProcess server({}, {{"PATH", "/nonexistent"}});
  const auto r = put(server.port(), "/api/shader", {{"lighting", kAmbient}});
  EXPECT_EQ(r.status, 503) << r.body;
  EXPECT_NE(r.json()["error"].get<std::string>().find("glslang-tools"), std::string::npos);
  EXPECT_EQ(http(server.port(), "GET", "/api/shader").json()["version"], 1);
  EXPECT_EQ(http(server.port(), "DELETE", "/api/shader").status, 200) << "nothing to check";
}

TEST(Shader, ViewersAreToldAndAJoiningViewerGetsTheRoomsShader) {
  ServerProcess server;
  const auto port = server.port();
  WsClient ws(port, "/api/rooms/ws-room/ws");
  ASSERT_TRUE(ws.read_frame(10s));
  ASSERT_EQ(put(port, "/api/rooms/ws-room/shader", {{"lighting", kAmbient}}).status, 200);
  const auto told = ws.read_type("shader", 30s);
  ASSERT_TRUE(told);
  EXPECT_EQ((*told)["version"], 2);
  EXPECT_EQ((*told)["lighting"]["origin"], "room");
  EXPECT_EQ((*told)["lighting"]["source"], kAmbient);
  EXPECT_EQ((*told)["deform"]["origin"], "lecture");
  EXPECT_TRUE(ws.read_frame(10s)) << "a new frame, drawn with it";

  WsClient late(port, "/api/rooms/ws-room/ws");
  const auto joined = late.read_type("shader", 30s);
  ASSERT_TRUE(joined);
  EXPECT_EQ((*joined)["version"], 2);
  ASSERT_EQ(http(port, "DELETE", "/api/rooms/ws-room/shader").status, 200);
  const auto back = ws.read_type("shader", 30s);
  ASSERT_TRUE(back);
  EXPECT_EQ((*back)["version"], 3);
  EXPECT_EQ((*back)["lighting"]["origin"], "lecture");
  EXPECT_EQ((*back)["lighting"]["source"], lecture_file("lighting.glsl"));
}

TEST(Shader, AShaderMessageOnTheWebSocketDoesWhatAPutDoes) {
  const std::string student = "student-Tok-77c2";
  ServerProcess server({}, {{"LITSTREAM_ADMIN_TOKEN", kAdmin}});
  const auto port = server.port();
  ASSERT_TRUE(protected_room(port, "lab-02", student));
  WsClient ws(port, "/api/rooms/lab-02/ws");
  ASSERT_TRUE(ws.read_frame(10s));
  // Protected: nothing without the room's token.
  ASSERT_TRUE(ws.send_text(json{{"type", "shader"}, {"lighting", kAmbient}}.dump()));
  const auto refused = ws.read_type("error", 30s);
  ASSERT_TRUE(refused);
  EXPECT_NE((*refused)["error"].get<std::string>().find("protected"), std::string::npos);
  ws.send_text(json{{"type", "auth"}, {"token", student}}.dump());
  ASSERT_EQ((*ws.read_type("auth", 5s))["ok"], true);
  // A bad source: an error with the student's lines; nothing changes.
  ASSERT_TRUE(ws.send_text(json{{"type", "shader"}, {"lighting", kUndeclared}}.dump()));
  const auto bad = ws.read_type("error", 30s);
  ASSERT_TRUE(bad);
  ASSERT_TRUE((*bad)["errors"].is_array()) << bad->dump();
  EXPECT_EQ((*bad)["errors"][0]["file"], "lighting");
  EXPECT_EQ((*bad)["errors"][0]["line"], 4);
  EXPECT_EQ(http(port, "GET", "/api/rooms/lab-02/shader").json()["version"], 1);
  // A good one: applied, and told as to every viewer.
  ASSERT_TRUE(ws.send_text(json{{"type", "shader"}, {"lighting", kAmbient}}.dump()));
  const auto told = ws.read_type("shader", 30s);
  ASSERT_TRUE(told);
  EXPECT_EQ((*told)["version"], 2);
  EXPECT_EQ((*told)["lighting"]["source"], kAmbient);
  // Back to the lecture's with null; a malformed message is an error with its path.
  ASSERT_TRUE(ws.send_text(json{{"type", "shader"}, {"lighting", nullptr}}.dump()));
  const auto back = ws.read_type("shader", 30s);
  ASSERT_TRUE(back);
  EXPECT_EQ((*back)["lighting"]["origin"], "lecture");
  ASSERT_TRUE(ws.send_text(json{{"type", "shader"}, {"vertex", "x"}}.dump()));
  const auto odd = ws.read_type("error", 30s);
  ASSERT_TRUE(odd);
  EXPECT_EQ((*odd)["path"], "/vertex");
}

TEST(Shader, ARoomsShaderIsSavedAndRestored) {
  const fs::path dir =
      fs::temp_directory_path() / ("litstream-shader-state-" + std::to_string(::getpid()));
  fs::remove_all(dir);
  const std::string deform =
      "uniform float uPhase;\n"
      "void deform(inout vec3 position, inout vec3 normal, vec3 tangent, vec2 curvature,\n"
      "            vec3 weight) {\n"
      "  position *= 1.0 + 0.1 * sin(uPhase);\n"
      "}\n";
  Rgba before;
  {
    ServerProcess server({"--state-dir", dir.string()});
    ASSERT_EQ(put(server.port(), "/api/rooms/saved/shader", {{"lighting", kAmbient}}).status, 200);
    ASSERT_EQ(put(server.port(), "/api/rooms/saved/shader", {{"deform", deform}}).status, 200);
    before = frame_png(server.port(), "saved");
    EXPECT_EQ(server.terminate(), 0);
  }
  {
    // Checked again before it is drawn (net/saved_shaders.hpp): the lecture's until then,
    // then its own as one more version.
    ServerProcess server({"--state-dir", dir.string()});
    json doc;
    EXPECT_TRUE(wait_until(
        [&] {
          doc = http(server.port(), "GET", "/api/rooms/saved/shader").json();
          return doc["lighting"]["origin"] == "room";
        },
        std::chrono::seconds(30)))
        << doc.dump();
    EXPECT_EQ(doc["version"], 4);
    EXPECT_EQ(doc["lighting"]["source"], kAmbient);
    EXPECT_EQ(doc["deform"]["source"], deform);
    EXPECT_EQ(doc["deform"]["origin"], "room");
    EXPECT_EQ(frame_png(server.port(), "saved").pixels, before.pixels);
    EXPECT_EQ(http(server.port(), "GET", "/api/shader").json()["version"], 1) << "other rooms";
    EXPECT_EQ(server.terminate(), 0);
  }
  fs::remove_all(dir);
}

// A saved shader that no longer passes (here: the file was edited by hand; as well the
// lecture's files or the driver may have changed) is not drawn: the room stays on the
// lecture's shader and says why, and a room beside it gets its own shader back.
TEST(Shader, ASavedShaderThatNoLongerPassesIsNotDrawnAfterARestart) {
  const fs::path dir =
      fs::temp_directory_path() / ("litstream-shader-recheck-" + std::to_string(::getpid()));
  fs::remove_all(dir);
  {
    ServerProcess server({"--state-dir", dir.string()});
    ASSERT_EQ(put(server.port(), "/api/rooms/broken/shader", {{"lighting", kAmbient}}).status, 200);
    ASSERT_EQ(put(server.port(), "/api/rooms/good/shader", {{"lighting", kAmbient}}).status, 200);
    EXPECT_EQ(server.terminate(), 0);
  }
  {
    std::ifstream in(dir / "rooms.json");
    json saved = json::parse(in);
    in.close();
    for (auto& room : saved["rooms"])
      if (room["name"] == "broken") room["shader"]["lighting"] = kUndeclared;
    std::ofstream(dir / "rooms.json") << saved.dump();
  }
  {
    ServerProcess server({"--state-dir", dir.string()});
    json broken, good;
    EXPECT_TRUE(wait_until(
        [&] {
          broken = http(server.port(), "GET", "/api/rooms/broken/shader").json();
          good = http(server.port(), "GET", "/api/rooms/good/shader").json();
          return broken.contains("fallback") && good["lighting"]["origin"] == "room";
        },
        std::chrono::seconds(30)))
        << broken.dump() << "\n"
        << good.dump();
    EXPECT_EQ(broken["lighting"]["origin"], "lecture");
    EXPECT_NE(broken.value("fallback", std::string()).find("brightness"), std::string::npos)
        << broken.dump();
    EXPECT_EQ(frame_png(server.port(), "broken").pixels, frame_png(server.port()).pixels)
        << "drawn with the lecture's shader, as the default room is";
    EXPECT_EQ(server.terminate(), 0);
  }
  fs::remove_all(dir);
}

}  // namespace
}  // namespace litstream::itest
