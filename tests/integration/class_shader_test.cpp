// The teacher's shader for a class through a real server (docs/classroom.md, POST|DELETE
// /api/class/shader): a good source reaches every room of the class (version, the viewers'
// "shader" message, GET of each room), a bad one changes none and is told at the student's
// lines, the admin token, a locked room, the reset, the state across a restart; and what the
// room listing says of a room's shader (its own files, the last refused try until a success).
#include <gtest/gtest.h>

#include <map>

#include "clients.hpp"
#include "server_process.hpp"
#include "shader_sources.hpp"
#include "timing.hpp"

namespace litstream::itest {
namespace {

using Headers = std::vector<std::pair<std::string, std::string>>;
using nlohmann::json;

const std::string kAdmin = "teacher-Admin-3b8d21";
const Headers kJson{{"Content-Type", "application/json"}};

Headers as(const std::string& token, Headers more = kJson) {
  more.emplace_back("Authorization", "Bearer " + token);
  return more;
}

HttpResult push(std::uint16_t port, const json& body, const std::string& klass = "lab",
                const Headers& headers = as(kAdmin)) {
  return http(port, "POST", "/api/class/shader" + (klass.empty() ? "" : "?class=" + klass),
              body.dump(), headers);
}

json shader_of(std::uint16_t port, const std::string& room) {
  const auto r = http(port, "GET", "/api/rooms/" + room + "/shader");
  EXPECT_EQ(r.status, 200) << r.body;
  return r.status == 200 ? r.json() : json();
}

json listed(std::uint16_t port, const std::string& room) {
  const auto r = http(port, "GET", "/api/rooms/" + room);
  EXPECT_EQ(r.status, 200) << r.body;
  return r.status == 200 ? r.json() : json();
}

// The probe's cost check is not what these tests are about, and on a loaded machine it can
// find even an ambient-only shader over 4x the lecture's (seen: 4.4x and 5.2x at load 10).
std::vector<std::string> without_cost_check(std::vector<std::string> args) {
  args.insert(args.end(), {"--shader-cost-factor", "0"});
  return args;
}

// A server in admin mode with the class lab-01 … lab-03 and a room of another class.
struct ClassServer {
  ServerProcess server;
  explicit ClassServer(std::vector<std::string> args = {})
      : server(without_cost_check(std::move(args)), {{"LITSTREAM_ADMIN_TOKEN", kAdmin}}) {
    const auto r =
        http(port(), "POST", "/api/class/rooms", R"({"prefix":"lab","count":3})", as(kAdmin));
    EXPECT_TRUE(r.status == 201 || r.status == 409) << r.body;  // 409: restored from its state
    http(port(), "POST", "/api/rooms", R"({"name":"other-01"})", as(kAdmin));
    if (r.status != 201) return;
    const json made = r.json();
    for (const auto& room : made["rooms"])
      tokens[room["name"].get<std::string>()] = room["token"].get<std::string>();
  }
  std::uint16_t port() const { return server.port(); }
  std::map<std::string, std::string> tokens;
};

TEST(ClassShader, AGoodSourceReachesEveryRoomOfTheClass) {
  ClassServer c;
  const auto port = c.port();
  WsClient viewer(port, "/api/rooms/lab-02/ws");
  ASSERT_TRUE(viewer.read_frame(10s));
  const auto r = push(port, {{"lighting", kAmbient}});
  ASSERT_EQ(r.status, 200) << r.body;
  const json answer = r.json();
  EXPECT_EQ(answer["applied"], 3);
  EXPECT_EQ(answer["refused"], 0);
  ASSERT_EQ(answer["results"].size(), 3u) << r.body;
  for (const auto& result : answer["results"]) {
    EXPECT_EQ(result["ok"], true) << result;
    EXPECT_EQ(result["version"], 2) << result;
  }
  for (const std::string room : {"lab-01", "lab-02", "lab-03"}) {
    const json doc = shader_of(port, room);
    EXPECT_EQ(doc["version"], 2) << room;
    EXPECT_EQ(doc["lighting"]["origin"], "room") << room;
    EXPECT_EQ(doc["lighting"]["source"], kAmbient) << room;
    EXPECT_EQ(doc["deform"]["origin"], "lecture") << room;
  }
  const auto told = viewer.read_type("shader", 5s);
  ASSERT_TRUE(told) << "the viewer of lab-02 is told";
  EXPECT_EQ((*told)["version"], 2);
  EXPECT_EQ((*told)["lighting"]["source"], kAmbient);
  EXPECT_EQ(shader_of(port, "other-01")["version"], 1) << "another class is not touched";
  EXPECT_EQ(shader_of(port, "default")["version"], 1);

  // The listing says so, and the pushed deform comes with the lighting the next time.
  const json listing = listed(port, "lab-03")["shader"];
  EXPECT_EQ(listing["lighting"], "room");
  EXPECT_EQ(listing["deform"], "lecture");
  EXPECT_EQ(listing["version"], 2);
  const auto both = push(port, {{"lighting", kAmbient}, {"deform", lecture_file("deform.glsl")}});
  ASSERT_EQ(both.status, 200) << both.body;
  EXPECT_EQ(shader_of(port, "lab-01")["deform"]["origin"], "room");
  EXPECT_EQ(shader_of(port, "lab-01")["version"], 3);
}

TEST(ClassShader, ABadSourceChangesNoRoomAndIsToldAtTheStudentsLines) {
  ClassServer c;
  const auto port = c.port();
  // lab-01 has its own shader already: it keeps it.
  ASSERT_EQ(http(port, "PUT", "/api/rooms/lab-01/shader", json{{"lighting", kAmbient}}.dump(),
                 as(c.tokens["lab-01"]))
                .status,
            200);
  const auto bad = push(port, {{"lighting", kUndeclared}});
  ASSERT_EQ(bad.status, 400) << bad.body;
  const json e = bad.json();
  ASSERT_TRUE(e["errors"].is_array() && !e["errors"].empty()) << bad.body;
  EXPECT_EQ(e["errors"][0]["file"], "lighting");
  EXPECT_EQ(e["errors"][0]["line"], 4);
  EXPECT_EQ(e["errors"][0]["column"], 24);
  EXPECT_NE(e["error"].get<std::string>().find("line 4"), std::string::npos) << e["error"];
  EXPECT_FALSE(e.contains("results")) << "no room was tried one by one";

  const std::string loop =
      "void deform(inout vec3 p, inout vec3 n, vec3 t, vec2 c, vec3 w) {\n"
      "  for (int i = 0; i < 100; i++) { p *= 1.001; }\n"
      "}\n";
  const auto loops = push(port, {{"deform", loop}});
  ASSERT_EQ(loops.status, 400) << loops.body;
  EXPECT_EQ(loops.json()["errors"][0]["file"], "deform");
  EXPECT_EQ(loops.json()["errors"][0]["line"], 2);

  EXPECT_EQ(shader_of(port, "lab-01")["version"], 2);
  EXPECT_EQ(shader_of(port, "lab-01")["lighting"]["source"], kAmbient);
  for (const std::string room : {"lab-02", "lab-03"}) {
    EXPECT_EQ(shader_of(port, room)["version"], 1) << room;
    EXPECT_TRUE(listed(port, room)["shader"]["refused"].is_null())
        << "the teacher's refusal is not a room's failed try";
  }
}

TEST(ClassShader, OnlyTheAdminMayAndABadRequestChangesNothing) {
  ClassServer c;
  const auto port = c.port();
  const json body{{"lighting", kAmbient}};
  EXPECT_EQ(push(port, body, "lab", kJson).status, 401);
  EXPECT_EQ(push(port, body, "lab", as("wrong-token-1234")).status, 403);
  EXPECT_EQ(push(port, body, "lab", as(c.tokens["lab-01"])).status, 403) << "a student's token";
  EXPECT_EQ(http(port, "DELETE", "/api/class/shader?class=lab", "", kJson).status, 401);
  Headers other = as(kAdmin);
  other.emplace_back("Origin", "http://evil.example");
  EXPECT_EQ(push(port, body, "lab", other).status, 403) << "a page of another origin";
  EXPECT_EQ(push(port, body, "Bad_Class").status, 400);
  for (const std::string text : {R"({})", R"({"lighting":1})", R"({"vertex":"x"})", R"([])",
                                 R"({"lighting":"x","rooms":[]})", "{"})
    EXPECT_EQ(http(port, "POST", "/api/class/shader?class=lab", text, as(kAdmin)).status, 400)
        << text;
  EXPECT_EQ(http(port, "POST", "/api/class/shader?class=lab", body.dump(),
                 {{"Authorization", "Bearer " + kAdmin}})
                .status,
            415);
  EXPECT_EQ(http(port, "GET", "/api/class/shader", "", as(kAdmin)).status, 405);
  for (const std::string room : {"lab-01", "lab-02", "lab-03"})
    EXPECT_EQ(shader_of(port, room)["version"], 1) << room;

  ServerProcess open_server;  // no admin mode: 403, saying how to start one
  const auto r = push(open_server.port(), body, "", kJson);
  EXPECT_EQ(r.status, 403) << r.body;
  EXPECT_NE(r.body.find("LITSTREAM_ADMIN_TOKEN"), std::string::npos) << r.body;
}

TEST(ClassShader, ALockedRoomTakesItFromTheTeacherAsTheClassPatchDoes) {
  ClassServer c;
  const auto port = c.port();
  ASSERT_EQ(http(port, "POST", "/api/rooms/lab-02/lock", "", as(kAdmin)).status, 200);
  const auto r = push(port, {{"lighting", kAmbient}});
  ASSERT_EQ(r.status, 200) << r.body;
  EXPECT_EQ(r.json()["applied"], 3);
  EXPECT_EQ(shader_of(port, "lab-02")["lighting"]["source"], kAmbient);
  EXPECT_EQ(listed(port, "lab-02")["locked"], true) << "still locked";
  // The student may not change it back while it is locked.
  EXPECT_EQ(http(port, "DELETE", "/api/rooms/lab-02/shader", "", as(c.tokens["lab-02"])).status,
            423);
}

TEST(ClassShader, ARoomListAndTheResetToTheLecturesShader) {
  ClassServer c;
  const auto port = c.port();
  const auto some =
      push(port, {{"lighting", kAmbient}, {"rooms", {"lab-01", "lab-03", "nope-01"}}});
  ASSERT_EQ(some.status, 200) << some.body;
  EXPECT_EQ(some.json()["applied"], 2);
  EXPECT_EQ(some.json()["refused"], 1);
  const json results = some.json()["results"];
  ASSERT_EQ(results.size(), 3u);
  EXPECT_EQ(results[2]["room"], "nope-01");
  EXPECT_EQ(results[2]["status"], 404);
  EXPECT_EQ(shader_of(port, "lab-02")["version"], 1) << "not in the list";
  const auto outside = push(port, {{"lighting", kAmbient}, {"rooms", {"other-01"}}});
  ASSERT_EQ(outside.status, 200) << outside.body;
  EXPECT_EQ(outside.json()["results"][0]["status"], 404) << "not in class lab";

  const auto reset = http(port, "DELETE", "/api/class/shader?class=lab", "", as(kAdmin));
  ASSERT_EQ(reset.status, 200) << reset.body;
  std::map<std::string, json> by_room;
  const json reset_results = reset.json()["results"];
  for (const auto& r : reset_results) by_room[r["room"].get<std::string>()] = r;
  EXPECT_EQ(by_room["lab-01"]["changed"], true);
  EXPECT_EQ(by_room["lab-01"]["version"], 3);
  EXPECT_EQ(by_room["lab-02"]["changed"], false) << "it had none of its own";
  EXPECT_EQ(by_room["lab-02"]["version"], 1);
  EXPECT_EQ(shader_of(port, "lab-03")["lighting"]["origin"], "lecture");
  // Null files do the same as DELETE.
  ASSERT_EQ(push(port, {{"lighting", kAmbient}}).status, 200);
  const auto nulls = push(port, {{"lighting", nullptr}, {"deform", nullptr}});
  ASSERT_EQ(nulls.status, 200) << nulls.body;
  EXPECT_EQ(shader_of(port, "lab-02")["lighting"]["origin"], "lecture");
  EXPECT_EQ(shader_of(port, "lab-02")["version"], 3);
}

TEST(ClassShader, APushedShaderIsSavedAcrossARestart) {
  ScratchDir dir("class-shader-state");
  {
    ClassServer c({"--state-dir", dir.path.string()});
    const auto pushed = push(c.port(), {{"lighting", kAmbient}});
    ASSERT_EQ(pushed.status, 200) << pushed.body;
    EXPECT_EQ(c.server.terminate(), 0);
  }
  // Checked again at start (one check for the three: the same files), then each room's own
  // again as its next version.
  ClassServer c({"--state-dir", dir.path.string()});
  for (const std::string room : {"lab-01", "lab-02", "lab-03"}) {
    json doc;
    EXPECT_TRUE(wait_until(
        [&] {
          doc = shader_of(c.port(), room);
          return doc["lighting"]["source"] == kAmbient;
        },
        std::chrono::seconds(30)))
        << room << ": " << doc.dump();
    EXPECT_EQ(doc["version"], 3) << room;
  }
  EXPECT_EQ(c.server.terminate(), 0);
}

TEST(ClassShader, TheListingSaysARoomsOwnShaderAndItsLastRefusedTry) {
  ClassServer c;
  const auto port = c.port();
  const auto put = [&](const std::string& source) {
    return http(port, "PUT", "/api/rooms/lab-01/shader", json{{"lighting", source}}.dump(),
                as(c.tokens["lab-01"]));
  };
  json s = listed(port, "lab-01")["shader"];
  EXPECT_EQ(s["lighting"], "lecture");
  EXPECT_EQ(s["deform"], "lecture");
  EXPECT_EQ(s["version"], 1);
  EXPECT_TRUE(s["fallback"].is_null());
  EXPECT_TRUE(s["refused"].is_null());

  ASSERT_EQ(put(kUndeclared).status, 400);
  s = listed(port, "lab-01")["shader"];
  ASSERT_TRUE(s["refused"].is_object()) << s;
  EXPECT_EQ(s["refused"]["error"].get<std::string>().rfind("lighting.glsl line 4: ", 0), 0u)
      << s["refused"];
  EXPECT_NE(s["refused"]["error"].get<std::string>().find("brightness"), std::string::npos);
  EXPECT_GE(s["refused"]["seconds_ago"].get<double>(), 0.0);
  EXPECT_LT(s["refused"]["seconds_ago"].get<double>(), 60.0);
  EXPECT_EQ(s["refused"]["at"].get<std::string>().size(), 20u) << "YYYY-MM-DDTHH:MM:SSZ";
  EXPECT_EQ(s["version"], 1) << "nothing applied";
  // The teacher's listing of the class has it too.
  bool found = false;
  const json class_rooms = http(port, "GET", "/api/rooms?class=lab").json()["rooms"];
  for (const auto& room : class_rooms)
    if (room["name"] == "lab-01") found = room["shader"]["refused"].is_object();
  EXPECT_TRUE(found);

  ASSERT_EQ(put(kAmbient).status, 200);
  s = listed(port, "lab-01")["shader"];
  EXPECT_TRUE(s["refused"].is_null()) << "a success clears it";
  EXPECT_EQ(s["lighting"], "room");
  EXPECT_EQ(s["version"], 2);

  // A refused "shader" message on the room's WebSocket counts the same.
  WsClient ws(port, "/api/rooms/lab-01/ws");
  ASSERT_TRUE(ws.send_text(json{{"type", "auth"}, {"token", c.tokens["lab-01"]}}.dump()));
  ASSERT_EQ((*ws.read_type("auth", 5s))["ok"], true);
  ASSERT_TRUE(ws.send_text(json{{"type", "shader"}, {"deform", "void deform() {}\n"}}.dump()));
  ASSERT_TRUE(ws.read_type("error", 5s));
  s = listed(port, "lab-01")["shader"];
  ASSERT_TRUE(s["refused"].is_object()) << s;
  EXPECT_EQ(s["refused"]["error"].get<std::string>().rfind("deform.glsl", 0), 0u) << s["refused"];
}

}  // namespace
}  // namespace litstream::itest
