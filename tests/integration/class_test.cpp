// The teacher's API through a real server (docs/classroom.md): a class of rooms in one step,
// locks, one change to many rooms, the spotlight, what survives a restart, and guessing
// tokens made useless by the per-address auth throttle. Every status of these endpoints.
#include <gtest/gtest.h>
#include <unistd.h>

#include <atomic>
#include <filesystem>
#include <thread>

#include "clients.hpp"
#include "server_process.hpp"

namespace litstream::itest {
namespace {

namespace fs = std::filesystem;
using Headers = std::vector<std::pair<std::string, std::string>>;
using nlohmann::json;

const std::string kAdmin = "teacher-Admin-7c1f9e";
const Headers kJsonBody{{"Content-Type", "application/json"}};

Headers as(const std::string& token, Headers more = kJsonBody) {
  more.emplace_back("Authorization", "Bearer " + token);
  return more;
}

HttpResult post(std::uint16_t port, const std::string& target, const json& body,
                const Headers& headers = as(kAdmin)) {
  return http(port, "POST", target, body.dump(), headers);
}

HttpResult patch_room(std::uint16_t port, const std::string& room, const std::string& body,
                      const Headers& headers = kJsonBody) {
  return http(port, "PATCH", "/api/rooms/" + room + "/params", body, headers);
}

double shininess(std::uint16_t port, const std::string& room) {
  return http(port, "GET", "/api/rooms/" + room + "/params")
      .json()["material"]["shininess"]
      .get<double>();
}

json room_entry(std::uint16_t port, const std::string& room) {
  const json listing = http(port, "GET", "/api/rooms").json();
  for (const auto& r : listing["rooms"])
    if (r["name"] == room) return r;
  return nullptr;
}

// The class sheet: room name → token.
std::map<std::string, std::string> make_class(std::uint16_t port, const std::string& prefix,
                                              int count) {
  const auto r = post(port, "/api/class/rooms", {{"prefix", prefix}, {"count", count}});
  EXPECT_EQ(r.status, 201) << r.body;
  std::map<std::string, std::string> sheet;
  if (r.status != 201) return sheet;
  const json made = r.json();
  for (const auto& room : made["rooms"])
    sheet[room["name"].get<std::string>()] = room["token"].get<std::string>();
  return sheet;
}

struct TempDir {
  fs::path path;
  explicit TempDir(const std::string& tag)
      : path(fs::temp_directory_path() /
             ("litstream-class-" + tag + "-" + std::to_string(::getpid()))) {
    fs::remove_all(path);
    fs::create_directories(path);
  }
  ~TempDir() { fs::remove_all(path); }
};

TEST(Class, RoomsInOneStepEachWithAStrongTokenAllOrNothing) {
  ServerProcess server({"--max-rooms", "12"}, {{"LITSTREAM_ADMIN_TOKEN", kAdmin}});
  const auto port = server.port();
  const auto made = post(port, "/api/class/rooms", {{"prefix", "physics"}, {"count", 10}});
  ASSERT_EQ(made.status, 201) << made.body;
  const auto doc = made.json();
  EXPECT_EQ(doc["class"], "physics");
  ASSERT_EQ(doc["rooms"].size(), 10u);
  EXPECT_EQ(doc["rooms"][0]["name"], "physics-01");
  EXPECT_EQ(doc["rooms"][9]["name"], "physics-10");
  EXPECT_EQ(doc["rooms"][0]["url"], "/?room=physics-01");
  std::set<std::string> tokens;
  for (const auto& r : doc["rooms"]) {
    const std::string token = r["token"];
    EXPECT_EQ(token.size(), 16u) << "16 base32 characters: 80 random bits";
    EXPECT_EQ(token.find_first_not_of("abcdefghijklmnopqrstuvwxyz234567"), std::string::npos);
    tokens.insert(token);
  }
  EXPECT_EQ(tokens.size(), 10u);
  // a student's token opens their room only; the tokens are not shown again
  const std::string t3 = doc["rooms"][2]["token"];
  EXPECT_EQ(patch_room(port, "physics-03", R"({"material":{"shininess":33}})", as(t3)).status, 200);
  EXPECT_EQ(patch_room(port, "physics-04", R"({"material":{"shininess":33}})", as(t3)).status, 403);
  EXPECT_EQ(http(port, "GET", "/api/rooms").body.find(t3), std::string::npos);
  EXPECT_EQ(room_entry(port, "physics-03")["protected"], true);
  EXPECT_GE(room_entry(port, "physics-03")["changed_seconds_ago"].get<double>(), 0.0);
  EXPECT_TRUE(room_entry(port, "physics-04")["changed_seconds_ago"].is_null()) << "never changed";

  // all or nothing: a name taken, or more than --max-rooms allows
  const auto again = post(port, "/api/class/rooms", {{"prefix", "physics"}, {"count", 1}});
  EXPECT_EQ(again.status, 409);
  EXPECT_NE(again.json()["error"].get<std::string>().find("physics-01"), std::string::npos);
  const auto big = post(port, "/api/class/rooms", {{"prefix", "chem"}, {"count", 2}});
  EXPECT_EQ(big.status, 409) << "default + 10 + 2 > 12";
  EXPECT_NE(big.json()["error"].get<std::string>().find("--max-rooms"), std::string::npos);
  EXPECT_EQ(http(port, "GET", "/api/rooms").json()["rooms"].size(), 11u) << "none half-made";
  EXPECT_EQ(post(port, "/api/class/rooms", {{"prefix", "chem"}, {"count", 1}}).status, 201);

  // bad bodies: 400 (415 without JSON), nothing made
  for (const json& bad :
       {json{{"prefix", "Chem"}, {"count", 1}}, json{{"prefix", "c"}},
        json{{"prefix", "c"}, {"count", 0}}, json{{"prefix", "c"}, {"count", 1.5}},
        json{{"prefix", std::string(30, 'c')}, {"count", 1}},
        json{{"prefix", "c"}, {"count", 1}, {"owner", "me"}}, json::array()})
    EXPECT_EQ(post(port, "/api/class/rooms", bad).status, 400) << bad.dump();
  EXPECT_EQ(http(port, "POST", "/api/class/rooms", "{", as(kAdmin)).status, 400);
  EXPECT_EQ(http(port, "POST", "/api/class/rooms", R"({"prefix":"c","count":1})",
                 {{"Authorization", "Bearer " + kAdmin}})
                .status,
            415);
  EXPECT_EQ(post(port, "/api/class/rooms?class=bio", {{"prefix", "chem"}, {"count", 1}}).status,
            400)
      << "?class= and the prefix disagree";
  // who may: the admin only
  EXPECT_EQ(post(port, "/api/class/rooms", {{"prefix", "x"}, {"count", 1}}, kJsonBody).status, 401);
  EXPECT_EQ(post(port, "/api/class/rooms", {{"prefix", "x"}, {"count", 1}}, as("nope")).status,
            403);
  EXPECT_EQ(http(port, "GET", "/api/class/rooms").status, 405);
  EXPECT_EQ(http(port, "GET", "/api/rooms").json()["rooms"].size(), 12u);
}

TEST(Class, WithoutAdminModeTheTeachersActionsSayHowToTurnItOn) {
  ServerProcess server;
  const auto port = server.port();
  const auto r = post(port, "/api/class/rooms", {{"prefix", "p"}, {"count", 2}}, kJsonBody);
  EXPECT_EQ(r.status, 403);
  EXPECT_NE(r.json()["error"].get<std::string>().find("LITSTREAM_ADMIN_TOKEN"), std::string::npos);
  EXPECT_EQ(http(port, "POST", "/api/rooms/default/lock").status, 403);
  EXPECT_EQ(
      post(port, "/api/class/patch", {{"rooms", "*"}, {"patch", json::object()}}, kJsonBody).status,
      403);
  EXPECT_EQ(room_entry(port, "default")["locked"], false);
}

TEST(Class, ALockedRoomStreamsButRefusesEveryoneButTheAdmin) {
  ServerProcess server({}, {{"LITSTREAM_ADMIN_TOKEN", kAdmin}});
  const auto port = server.port();
  const auto sheet = make_class(port, "lab", 2);
  ASSERT_EQ(sheet.size(), 2u);
  const std::string student = sheet.at("lab-01");
  WsClient ws(port, "/api/rooms/lab-01/ws");
  ASSERT_TRUE(ws.read_frame(10s));
  ws.send_text(json{{"type", "auth"}, {"token", student}}.dump());
  ASSERT_EQ((*ws.read_type("auth", 5s))["ok"], true);

  EXPECT_EQ(http(port, "POST", "/api/rooms/lab-01/lock").status, 401);
  EXPECT_EQ(http(port, "POST", "/api/rooms/lab-01/lock", "", as(student, {})).status, 403)
      << "a student cannot lock";
  EXPECT_EQ(http(port, "POST", "/api/rooms/nobody/lock", "", as(kAdmin, {})).status, 404);
  EXPECT_EQ(http(port, "POST", "/api/rooms/Bad_Name/lock", "", as(kAdmin, {})).status, 400);
  EXPECT_EQ(http(port, "GET", "/api/rooms/lab-01/lock").status, 405);
  const auto locked = http(port, "POST", "/api/rooms/lab-01/lock", "", as(kAdmin, {}));
  ASSERT_EQ(locked.status, 200) << locked.body;
  EXPECT_EQ(locked.json()["locked"], true);
  const auto told = ws.read_type("class", 5s);
  ASSERT_TRUE(told) << "the student's page is told";
  EXPECT_EQ((*told)["locked"], true);
  EXPECT_EQ(room_entry(port, "lab-01")["locked"], true);
  EXPECT_EQ(room_entry(port, "lab-02")["locked"], false);

  // REST: 423 for the student (with or without the token), the admin writes
  const auto refused = patch_room(port, "lab-01", R"({"material":{"shininess":5}})", as(student));
  EXPECT_EQ(refused.status, 423);
  EXPECT_NE(refused.json()["error"].get<std::string>().find("locked by the teacher"),
            std::string::npos);
  EXPECT_EQ(patch_room(port, "lab-01", R"({"material":{"shininess":5}})").status, 423);
  EXPECT_EQ(patch_room(port, "lab-01", R"({"material":{"shininess":6}})", as(kAdmin)).status, 200);
  // WebSocket: an error with the reason; the stream goes on
  ws.send_text(R"({"type":"params","patch":{"material":{"shininess":7}}})");
  const auto error = ws.read_type("error", 5s);
  ASSERT_TRUE(error);
  EXPECT_NE((*error)["error"].get<std::string>().find("locked"), std::string::npos);
  EXPECT_TRUE(ws.read_frame(10s)) << "a locked room still streams";
  EXPECT_DOUBLE_EQ(shininess(port, "lab-01"), 6.0);
  // a viewer joining a locked room hears it at once
  WsClient late(port, "/api/rooms/lab-01/ws");
  const auto late_told = late.read_type("class", 5s);
  ASSERT_TRUE(late_told);
  EXPECT_EQ((*late_told)["locked"], true);

  ASSERT_EQ(http(port, "DELETE", "/api/rooms/lab-01/lock", "", as(kAdmin, {})).status, 200);
  const auto unlocked = ws.read_type("class", 5s);
  ASSERT_TRUE(unlocked);
  EXPECT_EQ((*unlocked)["locked"], false);
  EXPECT_EQ(patch_room(port, "lab-01", R"({"material":{"shininess":8}})", as(student)).status, 200);
  const auto m = http(port, "GET", "/metrics").body;
  EXPECT_GE(metric(m, R"(litstream_refused_total{limit="locked"})"), 2.0);
}

// POST|DELETE /api/class/lock, as the teacher sends it: an optional body, else none.
HttpResult class_lock(std::uint16_t port, const std::string& method, const std::string& target,
                      const std::string& body = "", const Headers& headers = as(kAdmin, {})) {
  return http(port, method, target, body, headers);
}

std::vector<bool> locks(std::uint16_t port, std::initializer_list<const char*> rooms) {
  std::vector<bool> out;
  for (const char* room : rooms) out.push_back(room_entry(port, room)["locked"] == true);
  return out;
}

TEST(Class, OneRequestLocksEveryRoomOfTheClassAndNoOther) {
  ServerProcess server({}, {{"LITSTREAM_ADMIN_TOKEN", kAdmin}});
  const auto port = server.port();
  const auto m = make_class(port, "m", 3);
  const auto n = make_class(port, "n", 2);
  ASSERT_EQ(m.size(), 3u);
  WsClient ws(port, "/api/rooms/m-03/ws");
  ASSERT_TRUE(ws.read_type("params", 5s));

  // no body: every room of ?class=m, each with its own result
  const auto locked = class_lock(port, "POST", "/api/class/lock?class=m");
  ASSERT_EQ(locked.status, 200) << locked.body;
  const json doc = locked.json();
  EXPECT_EQ(doc["applied"], 3);
  EXPECT_EQ(doc["refused"], 0);
  ASSERT_EQ(doc["results"].size(), 3u);
  for (std::size_t i = 0; i < 3; ++i) {
    EXPECT_EQ(doc["results"][i]["room"], "m-0" + std::to_string(i + 1));
    EXPECT_EQ(doc["results"][i]["ok"], true);
    EXPECT_EQ(doc["results"][i]["locked"], true);
    EXPECT_EQ(doc["results"][i]["changed"], true);
  }
  EXPECT_EQ(locks(port, {"m-01", "m-02", "m-03", "n-01", "n-02", "default"}),
            (std::vector<bool>{true, true, true, false, false, false}));
  const auto told = ws.read_type("class", 5s);
  ASSERT_TRUE(told) << "the student's page is told";
  EXPECT_EQ((*told)["locked"], true);

  // the students' changes are refused (423), with their token or without; the other class's not
  const std::string patch = R"({"material":{"shininess":9}})";
  EXPECT_EQ(patch_room(port, "m-01", patch, as(m.at("m-01"))).status, 423);
  EXPECT_EQ(patch_room(port, "m-03", patch).status, 423);
  EXPECT_EQ(patch_room(port, "n-01", patch, as(n.at("n-01"))).status, 200);
  EXPECT_EQ(patch_room(port, "m-02", patch, as(kAdmin)).status, 200) << "the admin still may";

  // again: nothing changes, and each result says so
  const auto again = class_lock(port, "POST", "/api/class/lock?class=m").json();
  EXPECT_EQ(again["applied"], 3);
  for (const auto& r : again["results"]) EXPECT_EQ(r["changed"], false) << r.dump();

  // a list: unknown and out-of-class rooms get their own 404, the rest are unlocked
  const auto mixed = class_lock(port, "DELETE", "/api/class/lock?class=m",
                                R"({"rooms":["m-01","n-01","nobody","m-01"]})", as(kAdmin));
  ASSERT_EQ(mixed.status, 200) << mixed.body;
  const json results = mixed.json()["results"];
  ASSERT_EQ(results.size(), 3u) << "a name given twice is done once";
  EXPECT_EQ(results[0]["ok"], true);
  EXPECT_EQ(results[0]["locked"], false);
  EXPECT_EQ(results[1]["status"], 404);
  EXPECT_NE(results[1]["error"].get<std::string>().find("not in class"), std::string::npos);
  EXPECT_EQ(results[2]["status"], 404);
  EXPECT_EQ(mixed.json()["applied"], 1);
  EXPECT_EQ(mixed.json()["refused"], 2);
  EXPECT_EQ(locks(port, {"m-01", "m-02", "m-03", "n-01"}),
            (std::vector<bool>{false, true, true, false}));

  // unlock every room of the class: the students write again
  const auto unlocked = class_lock(port, "DELETE", "/api/class/lock?class=m");
  ASSERT_EQ(unlocked.status, 200) << unlocked.body;
  EXPECT_EQ(unlocked.json()["applied"], 3);
  const auto told_off = ws.read_type("class", 5s);
  ASSERT_TRUE(told_off);
  EXPECT_EQ((*told_off)["locked"], false);
  EXPECT_EQ(patch_room(port, "m-03", patch, as(m.at("m-03"))).status, 200);

  // without ?class=: every room of the server
  EXPECT_EQ(class_lock(port, "POST", "/api/class/lock").json()["applied"], 6);
  EXPECT_EQ(locks(port, {"default", "m-01", "n-02"}), (std::vector<bool>{true, true, true}));
  EXPECT_EQ(class_lock(port, "DELETE", "/api/class/lock").json()["applied"], 6);
}

TEST(Class, TheClassLockIsTheAdminsAloneAndRefusesBadInputWhole) {
  ServerProcess server({}, {{"LITSTREAM_ADMIN_TOKEN", kAdmin}});
  const auto port = server.port();
  const auto m = make_class(port, "m", 2);
  ASSERT_EQ(m.size(), 2u);
  for (const char* method : {"POST", "DELETE"}) {
    EXPECT_EQ(class_lock(port, method, "/api/class/lock?class=m", "", {}).status, 401) << method;
    EXPECT_EQ(class_lock(port, method, "/api/class/lock?class=m", "", as(m.at("m-01"), {})).status,
              403)
        << method << ": a student's token";
    EXPECT_EQ(class_lock(port, method, "/api/class/lock", "", as("wrong", {})).status, 403);
  }
  const auto get = http(port, "GET", "/api/class/lock?class=m");
  EXPECT_EQ(get.status, 405);
  EXPECT_EQ(get.header("allow"), "POST, DELETE");
  EXPECT_EQ(class_lock(port, "PUT", "/api/class/lock?class=m").status, 405);
  // ?class= is a class name
  for (const std::string& bad : {std::string("M"), std::string("m_1"), std::string(),
                                 std::string(40, 'm'), std::string("%00")})
    EXPECT_EQ(class_lock(port, "POST", "/api/class/lock?class=" + bad).status, 400) << bad;
  // a body is {"rooms": "*" or [names]}, as JSON
  for (const std::string bad :
       {R"({)", R"([])", R"({"rooms":"m-01"})", R"({"rooms":[]})", R"({"rooms":["M-01"]})",
        R"({"rooms":[1]})", R"({"room":"m-01"})", R"({"rooms":"*","locked":true})", R"(null)"})
    EXPECT_EQ(class_lock(port, "POST", "/api/class/lock?class=m", bad, as(kAdmin)).status, 400)
        << bad;
  EXPECT_EQ(class_lock(port, "POST", "/api/class/lock?class=m", R"({"rooms":"*"})", as(kAdmin, {}))
                .status,
            415)
      << "a body without Content-Type application/json";
  EXPECT_EQ(locks(port, {"m-01", "m-02", "default"}), (std::vector<bool>{false, false, false}))
      << "nothing half-applied";
  const auto r =
      class_lock(port, "POST", "/api/class/lock?class=m", R"({"rooms":"*"})", as(kAdmin));
  ASSERT_EQ(r.status, 200) << r.body;
  EXPECT_EQ(r.json()["applied"], 2);
}

TEST(Class, OnePatchOrResetReachesEveryRoomAtomicallyPerRoom) {
  ServerProcess server({}, {{"LITSTREAM_ADMIN_TOKEN", kAdmin}});
  const auto port = server.port();
  make_class(port, "a", 3);
  make_class(port, "b", 2);
  ASSERT_EQ(http(port, "POST", "/api/rooms/a-02/lock", "", as(kAdmin, {})).status, 200);
  WsClient ws(port, "/api/rooms/a-01/ws");
  ASSERT_TRUE(ws.read_type("params", 5s));

  // "*" with ?class=a: the class's three rooms (the locked one too: the admin sends it)
  const auto r = post(port, "/api/class/patch?class=a",
                      {{"rooms", "*"}, {"patch", {{"material", {{"shininess", 3}}}}}});
  ASSERT_EQ(r.status, 200) << r.body;
  EXPECT_EQ(r.json()["applied"], 3);
  EXPECT_EQ(r.json()["refused"], 0);
  const json answer = r.json();
  for (const auto& res : answer["results"]) {
    EXPECT_EQ(res["ok"], true);
    EXPECT_EQ(res["version"], 2);
  }
  for (const char* room : {"a-01", "a-02", "a-03"}) EXPECT_DOUBLE_EQ(shininess(port, room), 3.0);
  EXPECT_NE(shininess(port, "b-01"), 3.0);
  const auto pushed = ws.read_type("params", 5s);
  ASSERT_TRUE(pushed) << "the student's page gets the new parameters";
  EXPECT_EQ((*pushed)["version"], 2);

  // a list: each room's own result; unknown and out-of-class rooms are 404, the rest apply
  const auto mixed =
      post(port, "/api/class/patch?class=a",
           {{"rooms", {"a-01", "nobody", "b-01", "a-01"}}, {"patch", {{"shading", "fragment"}}}});
  ASSERT_EQ(mixed.status, 200);
  const auto results = mixed.json()["results"];
  ASSERT_EQ(results.size(), 3u) << "a name given twice is done once";
  EXPECT_EQ(results[0]["ok"], true);
  EXPECT_EQ(results[1]["status"], 404);
  EXPECT_EQ(results[2]["status"], 404);
  EXPECT_EQ(mixed.json()["applied"], 1);
  EXPECT_EQ(http(port, "GET", "/api/rooms/b-01/params").json()["shading"], "vertex");

  // the whole server without ?class; a bad patch changes no room
  ASSERT_EQ(post(port, "/api/class/patch", {{"rooms", "*"}, {"patch", {{"shading", "fragment"}}}})
                .json()["applied"],
            6);
  const auto bad = post(port, "/api/class/patch",
                        {{"rooms", "*"}, {"patch", {{"material", {{"shininess", "shiny"}}}}}});
  EXPECT_EQ(bad.status, 400);
  EXPECT_EQ(bad.json()["path"], "/patch/material/shininess");
  EXPECT_EQ(http(port, "GET", "/api/rooms/b-02/params").header("x-litstream-version"), "2");
  // reset: the lecture's defaults (what PUT {} makes)
  const auto reset = post(port, "/api/class/patch", {{"rooms", {"a-01"}}, {"reset", true}});
  ASSERT_EQ(reset.status, 200);
  EXPECT_EQ(reset.json()["applied"], 1);
  ASSERT_EQ(http(port, "PUT", "/api/rooms/b-02/params", "{}", as(kAdmin)).status, 200);
  EXPECT_EQ(http(port, "GET", "/api/rooms/a-01/params").body,
            http(port, "GET", "/api/rooms/b-02/params").body);

  for (const json& body :
       {json{{"rooms", "*"}}, json{{"patch", json::object()}},
        json{{"rooms", "*"}, {"patch", json::object()}, {"reset", true}},
        json{{"rooms", "*"}, {"reset", false}}, json{{"rooms", json::array()}, {"reset", true}},
        json{{"rooms", {"Bad Name"}}, {"reset", true}}, json{{"rooms", "all"}, {"reset", true}},
        json{{"rooms", "*"}, {"reset", true}, {"extra", 1}}})
    EXPECT_EQ(post(port, "/api/class/patch", body).status, 400) << body.dump();
  EXPECT_EQ(post(port, "/api/class/patch?class=A_", {{"rooms", "*"}, {"reset", true}}).status, 400);
  EXPECT_EQ(post(port, "/api/class/patch", {{"rooms", "*"}, {"reset", true}}, kJsonBody).status,
            401);
  EXPECT_EQ(http(port, "PUT", "/api/class/patch", "{}", as(kAdmin)).status, 405);
}

TEST(Class, TheSpotlightShowsOneRoomToTheClassUntilItEnds) {
  ServerProcess server({}, {{"LITSTREAM_ADMIN_TOKEN", kAdmin}});
  const auto port = server.port();
  make_class(port, "p", 3);
  make_class(port, "q", 1);
  WsClient student(port, "/api/rooms/p-01/ws");
  WsClient other_class(port, "/api/rooms/q-01/ws");
  ASSERT_TRUE(student.read_type("params", 5s));
  ASSERT_TRUE(other_class.read_type("params", 5s));

  EXPECT_EQ(post(port, "/api/class/spotlight?class=p", {{"room", "nobody"}}).status, 404);
  EXPECT_EQ(post(port, "/api/class/spotlight?class=p", {{"room", 3}}).status, 400);
  EXPECT_EQ(post(port, "/api/class/spotlight?class=p", {{"room", "p-03"}}, kJsonBody).status, 401);
  const auto on = post(port, "/api/class/spotlight?class=p", {{"room", "p-03"}});
  ASSERT_EQ(on.status, 200) << on.body;
  EXPECT_EQ(on.json()["spotlight"], "p-03");
  const auto told = student.read_type("class", 5s);
  ASSERT_TRUE(told);
  EXPECT_EQ((*told)["spotlight"], "p-03");
  EXPECT_EQ((*told)["locked"], false);
  EXPECT_FALSE(other_class.read_type("class", 500ms)) << "another class is not affected";
  const auto listing = http(port, "GET", "/api/rooms?class=p").json();
  EXPECT_EQ(listing["spotlight"], "p-03");
  EXPECT_EQ(listing["rooms"].size(), 3u) << "?class= lists that class's rooms";
  EXPECT_EQ(room_entry(port, "p-02")["spotlight"], "p-03");
  EXPECT_EQ(room_entry(port, "q-01")["spotlight"], nullptr);
  EXPECT_EQ(http(port, "GET", "/api/rooms").json()["spotlight"], nullptr);
  // a student's own room is untouched under the spotlight
  EXPECT_EQ(http(port, "GET", "/api/rooms/p-01/params").header("x-litstream-version"), "1");

  const auto off = http(port, "DELETE", "/api/class/spotlight?class=p", "", as(kAdmin, {}));
  ASSERT_EQ(off.status, 200);
  EXPECT_EQ(off.json()["ended"], true);
  const auto back = student.read_type("class", 5s);
  ASSERT_TRUE(back);
  EXPECT_EQ((*back)["spotlight"], nullptr);
  EXPECT_EQ(
      http(port, "DELETE", "/api/class/spotlight?class=p", "", as(kAdmin, {})).json()["ended"],
      false);

  // the whole server's spotlight; deleting the room it shows ends it
  ASSERT_EQ(post(port, "/api/class/spotlight", {{"room", "q-01"}}).status, 200);
  ASSERT_EQ((*student.read_type("class", 5s))["spotlight"], "q-01");
  ASSERT_EQ(http(port, "DELETE", "/api/rooms/q-01", "", as(kAdmin, {})).status, 204);
  const auto ended = student.read_type("class", 5s);
  ASSERT_TRUE(ended);
  EXPECT_EQ((*ended)["spotlight"], nullptr);
  EXPECT_EQ(http(port, "GET", "/api/rooms").json()["spotlight"], nullptr);
  EXPECT_EQ(http(port, "PATCH", "/api/class/spotlight", "{}", as(kAdmin)).status, 405);
}

TEST(Class, LocksAndSpotlightsSurviveARestart) {
  TempDir tmp("restart");
  const std::string dir = (tmp.path / "state").string();
  {
    ServerProcess server({"--state-dir", dir}, {{"LITSTREAM_ADMIN_TOKEN", kAdmin}});
    const auto port = server.port();
    make_class(port, "k", 2);
    ASSERT_EQ(http(port, "POST", "/api/rooms/k-02/lock", "", as(kAdmin, {})).status, 200);
    ASSERT_EQ(post(port, "/api/class/spotlight?class=k", {{"room", "k-01"}}).status, 200);
    EXPECT_EQ(server.terminate(), 0);
  }
  ServerProcess server({"--state-dir", dir}, {{"LITSTREAM_ADMIN_TOKEN", kAdmin}});
  const auto port = server.port();
  EXPECT_EQ(room_entry(port, "k-02")["locked"], true);
  EXPECT_EQ(room_entry(port, "k-01")["locked"], false);
  EXPECT_EQ(room_entry(port, "k-02")["spotlight"], "k-01");
  EXPECT_EQ(http(port, "GET", "/api/rooms?class=k").json()["spotlight"], "k-01");
  EXPECT_EQ(patch_room(port, "k-02", R"({"shading":"fragment"})").status, 423);
  WsClient ws(port, "/api/rooms/k-02/ws");
  const auto told = ws.read_type("class", 5s);
  ASSERT_TRUE(told);
  EXPECT_EQ((*told)["locked"], true);
  EXPECT_EQ((*told)["spotlight"], "k-01");
}

// The teacher's grid: one WebSocket, the admin token first, then the listing once a second and
// a small picture of every room of the class, made from the room's frames (a watched room) or a
// snapshot at most once a second (a room nobody watches).
TEST(Class, TheTeachersGridStreamsSmallPicturesOfEveryRoomOfTheClass) {
  ServerProcess server({}, {{"LITSTREAM_ADMIN_TOKEN", kAdmin}});
  const auto port = server.port();
  make_class(port, "g", 3);
  make_class(port, "other", 1);
  WsClient student(port, "/api/rooms/g-01/ws");  // g-01 is watched: 30 fps of frames
  ASSERT_TRUE(student.read_frame(10s));

  EXPECT_THROW(WsClient(port, "/api/class/ws?class=Bad_Class"), std::runtime_error);
  WsClient grid(port, "/api/class/ws?class=g");
  grid.send_text(json{{"type", "auth"}, {"token", "not-the-admin"}}.dump());
  const auto refused = grid.read_type("auth", 5s);
  ASSERT_TRUE(refused);
  EXPECT_EQ((*refused)["ok"], false);
  EXPECT_FALSE(grid.read_type("tile", 1s)) << "nothing before the admin token";
  grid.send_text(json{{"type", "auth"}, {"token", kAdmin}}.dump());
  const auto ok = grid.read_type("auth", 5s);
  ASSERT_TRUE(ok);
  ASSERT_EQ((*ok)["ok"], true);

  // Until the listing came twice, every room's picture moved and the watched room's picture
  // followed 8 of its frames (3 a second: about 3 s; longer on a loaded machine).
  std::map<std::string, int> tiles;
  int listings = 0;
  const auto enough = [&] {
    return listings >= 2 && tiles["g-01"] >= 8 && tiles["g-02"] >= 2 && tiles["g-03"] >= 2;
  };
  const auto start = std::chrono::steady_clock::now();
  const auto until = start + scaled(60s);
  while (!enough() && std::chrono::steady_clock::now() < until) {
    const auto m = grid.read(1s);
    if (!m || m->binary) continue;
    const auto msg = json::parse(m->data);
    if (msg["type"] == "rooms") {
      ++listings;
      std::set<std::string> names;
      for (const auto& r : msg["rooms"]) names.insert(r["name"]);
      EXPECT_EQ(names, (std::set<std::string>{"g-01", "g-02", "g-03"})) << "the class's rooms";
    } else if (msg["type"] == "tile") {
      const auto jpeg = grid.read(5s);
      ASSERT_TRUE(jpeg && jpeg->binary) << "the picture follows its tile message";
      EXPECT_EQ(jpeg->data.size(), msg["bytes"].get<std::size_t>());
      const auto decoded = decode_jpeg(jpeg->data);
      ASSERT_TRUE(decoded) << "a real JPEG";
      EXPECT_EQ(decoded->width, msg["width"].get<int>());
      EXPECT_LE(decoded->width, 160) << "640 wide, decoded at 1/4";
      EXPECT_GT(decoded->mean, 5.0) << "a picture, not black";
      ++tiles[msg["room"].get<std::string>()];
    }
  }
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  EXPECT_GE(listings, 2);
  EXPECT_EQ(tiles.count("other-01"), 0u) << "another class's room";
  for (const char* room : {"g-01", "g-02", "g-03"}) EXPECT_GE(tiles[room], 2) << room << " moves";
  EXPECT_GE(tiles["g-01"], 8) << "a watched room's picture follows its frames (3 a second)";
  EXPECT_LE(tiles["g-02"], seconds + 2)
      << "a room nobody watches: a snapshot at most once a second (" << seconds << " s)";
  const auto rooms = http(port, "GET", "/api/rooms?class=g").json()["rooms"];
  for (const auto& r : rooms) {
    if (r["name"] == "g-02") {
      EXPECT_EQ(r["viewers"], 0) << "the grid is not a viewer";
    }
  }
}

TEST(Class, WithoutAdminModeThereIsNoTeachersGrid) {
  ServerProcess server;
  EXPECT_THROW(WsClient(server.port(), "/api/class/ws"), std::runtime_error);
  EXPECT_EQ(http(server.port(), "GET", "/api/class/ws").status, 426);
}

// The guesser of the issue: many connections from one address, trying 4-digit tokens. It
// must not get far, and the room's own student, on another address, gets in at once.
TEST(Class, GuessingTokensFromOneAddressIsSlowedDownAndOthersAreNot) {
  const std::string log =
      (fs::temp_directory_path() / ("litstream-guess-" + std::to_string(::getpid()) + ".log"))
          .string();
  ServerProcess server({}, {{"LITSTREAM_ADMIN_TOKEN", kAdmin}}, log);
  const auto port = server.port();
  ASSERT_EQ(post(port, "/api/rooms", {{"name", "target"}, {"token", "0042"}}).status, 201);

  std::atomic<int> next{0}, wrong{0}, slowed{0}, found{0}, other{0};
  std::atomic<long long> longest_wait{0};
  const auto until = std::chrono::steady_clock::now() + 4s;
  std::vector<std::thread> guessers;
  for (int c = 0; c < 8; ++c)
    guessers.emplace_back([&] {
      const ClientAddress attacker("127.0.0.66");
      while (std::chrono::steady_clock::now() < until) {
        char guess[8];
        std::snprintf(guess, sizeof guess, "%04d", next.fetch_add(1) % 10000);
        const auto r = patch_room(port, "target", R"({"shading":"fragment"})", as(guess));
        if (r.status == 200) ++found;
        else if (r.status == 403) ++wrong;
        else if (r.status == 429) {
          ++slowed;
          const long long s = std::stoll(r.header("retry-after"));
          if (s > longest_wait) longest_wait = s;
        } else ++other;
      }
    });
  for (auto& g : guessers) g.join();
  EXPECT_EQ(found.load(), 0) << "the token 0042 is among the first 50 guesses";
  EXPECT_EQ(other.load(), 0);
  EXPECT_LE(wrong.load(), 5 + 3) << "5 free, then 1 s, 2 s (4 s of guessing)";
  EXPECT_GT(slowed.load(), 0);
  EXPECT_GE(longest_wait.load(), 1);
  {  // the student on their own machine: at once
    const ClientAddress student("127.0.0.67");
    EXPECT_EQ(patch_room(port, "target", R"({"shading":"fragment"})", as("0042")).status, 200);
  }
  {  // the guesser's address, over WebSocket too: refused unread, with the wait
    const ClientAddress attacker("127.0.0.66");
    EXPECT_EQ(patch_room(port, "target", R"({"shading":"vertex"})", as("0042")).status, 429)
        << "even the right token, while the address must wait";
    WsClient ws(port, "/api/rooms/target/ws");
    ws.send_text(json{{"type", "auth"}, {"token", "0042"}}.dump());
    const auto auth = ws.read_type("auth", 5s);
    ASSERT_TRUE(auth);
    EXPECT_EQ((*auth)["ok"], false);
    EXPECT_GT((*auth)["retry_after_ms"].get<long long>(), 0);
  }
  const auto m = http(port, "GET", "/metrics").body;
  EXPECT_GE(metric(m, R"(litstream_refused_total{limit="auth_slowdown"})"), slowed.load());
  EXPECT_GE(metric(m, R"(litstream_refused_total{limit="forbidden"})"), wrong.load());
  // A clean exit (a sanitizer report fails it). It stops in about 130 ms in the plain build; a
  // sanitizer build beside the browser suites once took more than 5 s after the guessing.
  EXPECT_EQ(server.terminate(), 0);
  const std::string text = file_text(log);
  fs::remove(log);
  std::size_t warnings = 0;
  for (auto at = text.find("further attempts are slowed down"); at != std::string::npos;
       at = text.find("further attempts are slowed down", at + 1))
    ++warnings;
  EXPECT_EQ(warnings, 1u) << "logged once per burst";
  EXPECT_EQ(text.find("0042"), std::string::npos) << "never with the token";
}

}  // namespace
}  // namespace litstream::itest
