// Who draws the class, through a real server (docs/classroom.md): the teacher's render switch
// (POST /api/class/render) is the admin's alone, refuses bad bodies whole, reaches every viewer
// of the class in its "class" message (a viewer joining too), survives a restart, and starts
// from --default-render. GET /api/class/load shows what the server's drawing costs.
#include <gtest/gtest.h>

#include "clients.hpp"
#include "server_process.hpp"
#include "timing.hpp"

namespace litstream::itest {
namespace {

using nlohmann::json;
using Headers = std::vector<std::pair<std::string, std::string>>;

const std::string kAdmin = "render-Admin-52d0a4";

Headers bearer(const std::string& token, bool json_body = true) {
  Headers h{{"Authorization", "Bearer " + token}};
  if (json_body) h.emplace_back("Content-Type", "application/json");
  return h;
}

// The teacher's calls, with the admin token unless told otherwise.
struct Teacher {
  std::uint16_t port;

  HttpResult switch_to(const std::string& render, const std::string& klass = "",
                       const Headers& headers = bearer(kAdmin)) const {
    return http(port, "POST", "/api/class/render" + query(klass), json{{"render", render}}.dump(),
                headers);
  }
  HttpResult setting(const std::string& klass = "") const {
    return http(port, "GET", "/api/class/render" + query(klass), "", bearer(kAdmin, false));
  }
  json load(const std::string& klass = "") const {
    const auto r = http(port, "GET", "/api/class/load" + query(klass), "", bearer(kAdmin, false));
    EXPECT_EQ(r.status, 200) << r.body;
    return r.status == 200 ? r.json() : json();
  }
  void make_class(const std::string& prefix, int count) const {
    const auto r = http(port, "POST", "/api/class/rooms",
                        json{{"prefix", prefix}, {"count", count}}.dump(), bearer(kAdmin));
    ASSERT_EQ(r.status, 201) << r.body;
  }
  static std::string query(const std::string& klass) {
    return klass.empty() ? "" : "?class=" + klass;
  }
};

// A viewer of `room`. Its first messages come in no fixed order (a "class" message may come
// before "params"): read what the test waits for.
std::unique_ptr<WsClient> viewer(std::uint16_t port, const std::string& room) {
  return std::make_unique<WsClient>(port, "/api/rooms/" + room + "/ws");
}

TEST(ClassRender, OnlyTheAdminSwitchesWhoDrawsAndBadBodiesChangeNothing) {
  ServerProcess server({}, {{"LITSTREAM_ADMIN_TOKEN", kAdmin}});
  const Teacher teacher{server.port()};
  const auto port = server.port();
  teacher.make_class("p", 2);

  const auto unset = teacher.setting("p");
  ASSERT_EQ(unset.status, 200) << unset.body;
  EXPECT_EQ(unset.json(), (json{{"class", "p"}, {"render", "server"}})) << "today's behaviour";

  // who may: the admin token only
  Headers no_token{{"Content-Type", "application/json"}};
  EXPECT_EQ(teacher.switch_to("browser", "p", no_token).status, 401);
  EXPECT_EQ(teacher.switch_to("browser", "p", bearer("not-the-admin")).status, 403);
  EXPECT_EQ(http(port, "GET", "/api/class/render?class=p").status, 401);
  EXPECT_EQ(http(port, "GET", "/api/class/load").status, 401);

  // bad bodies: 400 (415 without JSON), each naming what is wrong
  for (const char* bad : {R"({"render":"gpu"})", R"({"render":"Browser"})", R"({"render":1})",
                          R"({"render":null})", R"({})", R"({"render":"browser","rooms":"*"})",
                          R"(["browser"])", R"("browser")", R"({"render":"browser")", ""}) {
    const auto r = http(port, "POST", "/api/class/render?class=p", bad, bearer(kAdmin));
    EXPECT_EQ(r.status, 400) << bad;
    EXPECT_TRUE(r.json().contains("error")) << bad;
  }
  EXPECT_EQ(http(port, "POST", "/api/class/render?class=p", R"({"render":"gpu"})", bearer(kAdmin))
                .json()["path"],
            "/render");
  EXPECT_EQ(http(port, "POST", "/api/class/render?class=p", R"({"render":"browser"})",
                 {{"Authorization", "Bearer " + kAdmin}, {"Content-Type", "text/plain"}})
                .status,
            415);
  EXPECT_EQ(teacher.switch_to("browser", "NOT_A_CLASS").status, 400);
  EXPECT_EQ(
      http(port, "PUT", "/api/class/render", R"({"render":"browser"})", bearer(kAdmin)).status,
      405);
  EXPECT_EQ(http(port, "POST", "/api/class/load", "{}", bearer(kAdmin)).status, 405);
  EXPECT_EQ(teacher.setting("p").json()["render"], "server") << "nothing half-applied";

  const auto on = teacher.switch_to("browser", "p");
  ASSERT_EQ(on.status, 200) << on.body;
  EXPECT_EQ(on.json(), (json{{"class", "p"}, {"render", "browser"}}));
  EXPECT_EQ(teacher.setting("p").json()["render"], "browser");
  EXPECT_EQ(teacher.setting().json()["render"], "server") << "the class's own, not the server's";
}

TEST(ClassRender, WithoutAdminModeTheSwitchSaysHowToTurnItOn) {
  ServerProcess server;
  const Teacher teacher{server.port()};
  const auto r = teacher.switch_to("browser", "", {{"Content-Type", "application/json"}});
  EXPECT_EQ(r.status, 403);
  EXPECT_NE(r.json()["error"].get<std::string>().find("LITSTREAM_ADMIN_TOKEN"), std::string::npos);
}

TEST(ClassRender, EveryViewerOfTheClassIsToldAndAViewerJoiningToo) {
  ServerProcess server({}, {{"LITSTREAM_ADMIN_TOKEN", kAdmin}});
  const Teacher teacher{server.port()};
  const auto port = server.port();
  teacher.make_class("p", 2);
  teacher.make_class("q", 1);
  auto student = viewer(port, "p-01");
  auto other_class = viewer(port, "q-01");
  ASSERT_TRUE(other_class->read_type("params", 5s));
  EXPECT_FALSE(student->read_type("class", 1s)) << "nothing to tell while drawn by the server";

  ASSERT_EQ(teacher.switch_to("browser", "p").status, 200);
  const auto told = student->read_type("class", 5s);
  ASSERT_TRUE(told);
  EXPECT_EQ(
      *told,
      (json{{"type", "class"}, {"locked", false}, {"spotlight", nullptr}, {"render", "browser"}}));
  EXPECT_FALSE(other_class->read_type("class", 500ms)) << "another class is not affected";

  auto joining = viewer(port, "p-02");
  const auto on_join = joining->read_type("class", 5s);
  ASSERT_TRUE(on_join) << "a viewer joining is told too";
  EXPECT_EQ((*on_join)["render"], "browser");

  // the whole server's setting: rooms of a class with its own setting keep theirs
  ASSERT_EQ(teacher.switch_to("auto").status, 200);
  const auto q_told = other_class->read_type("class", 5s);
  ASSERT_TRUE(q_told);
  EXPECT_EQ((*q_told)["render"], "auto");
  EXPECT_FALSE(student->read_type("class", 500ms)) << "class p has its own setting";
  EXPECT_EQ(teacher.setting().json(), (json{{"class", nullptr}, {"render", "auto"}}));

  // back to the server; the same setting again tells nobody anything new
  ASSERT_EQ(teacher.switch_to("server", "p").status, 200);
  const auto back = student->read_type("class", 5s);
  ASSERT_TRUE(back);
  EXPECT_EQ((*back)["render"], "server");
  ASSERT_EQ(teacher.switch_to("server", "p").status, 200);
  EXPECT_FALSE(student->read_type("class", 500ms));
  // the lock and the render setting travel together in one message
  ASSERT_EQ(http(port, "POST", "/api/rooms/p-01/lock", "", bearer(kAdmin, false)).status, 200);
  const auto locked = student->read_type("class", 5s);
  ASSERT_TRUE(locked);
  EXPECT_EQ((*locked)["locked"], true);
  EXPECT_EQ((*locked)["render"], "server");
}

TEST(ClassRender, TheSettingSurvivesARestart) {
  ScratchDir tmp("class-render-restart");
  const std::string dir = (tmp.path / "state").string();
  {
    ServerProcess server({"--state-dir", dir}, {{"LITSTREAM_ADMIN_TOKEN", kAdmin}});
    const Teacher teacher{server.port()};
    teacher.make_class("k", 2);
    ASSERT_EQ(teacher.switch_to("browser", "k").status, 200);
    ASSERT_EQ(teacher.switch_to("auto").status, 200);
    EXPECT_EQ(server.terminate(), 0);
  }
  ServerProcess server({"--state-dir", dir}, {{"LITSTREAM_ADMIN_TOKEN", kAdmin}});
  const Teacher teacher{server.port()};
  EXPECT_EQ(teacher.setting("k").json()["render"], "browser");
  EXPECT_EQ(teacher.setting().json()["render"], "auto");
  auto student = viewer(server.port(), "k-02");
  const auto told = student->read_type("class", 5s);
  ASSERT_TRUE(told);
  EXPECT_EQ((*told)["render"], "browser");
  auto plain = viewer(server.port(), "default");
  const auto told_default = plain->read_type("class", 5s);
  ASSERT_TRUE(told_default);
  EXPECT_EQ((*told_default)["render"], "auto") << "a room of no class follows the server's";
}

TEST(ClassRender, DefaultRenderSetsWhatEveryRoomStartsWith) {
  ServerProcess server({"--default-render", "browser"}, {{"LITSTREAM_ADMIN_TOKEN", kAdmin}});
  const Teacher teacher{server.port()};
  teacher.make_class("d", 1);
  EXPECT_EQ(teacher.setting("d").json()["render"], "browser");
  auto student = viewer(server.port(), "d-01");
  const auto told = student->read_type("class", 5s);
  ASSERT_TRUE(told);
  EXPECT_EQ((*told)["render"], "browser");
  EXPECT_EQ((*told)["locked"], false);
  ASSERT_EQ(teacher.switch_to("server", "d").status, 200);
  EXPECT_EQ((*student->read_type("class", 5s))["render"], "server") << "the teacher's wins";

  ServerProcess from_env({},
                         {{"LITSTREAM_ADMIN_TOKEN", kAdmin}, {"LITSTREAM_DEFAULT_RENDER", "auto"}});
  EXPECT_EQ(Teacher{from_env.port()}.setting().json()["render"], "auto");
}

TEST(ClassRender, TheLoadShowsRoomsDrawingTheirFpsAgainstTheTargetAndTheCoresBusy) {
  ServerProcess server({}, {{"LITSTREAM_ADMIN_TOKEN", kAdmin}});
  const Teacher teacher{server.port()};
  const auto port = server.port();
  teacher.make_class("m", 2);
  auto student = viewer(port, "m-01");
  ASSERT_TRUE(student->read_frame(10s));

  const auto room_of = [](const json& load, const std::string& name) {
    for (const auto& r : load["rooms"])
      if (r["name"] == name) return r;
    return json();
  };
  json load;
  // the server draws m-01 for its JPEG viewer; m-02 nobody watches
  ASSERT_TRUE(wait_until(
      [&] {
        load = teacher.load("m");
        return room_of(load, "m-01").value("fps", 0.0) > 0.0;
      },
      scaled(10s)))
      << load.dump();
  EXPECT_EQ(load["rooms"].size(), 2u);
  EXPECT_EQ(load["rooms_watched"], 1);
  EXPECT_EQ(load["rooms_drawing"], 1);
  EXPECT_EQ(load["render"], "server");
  EXPECT_GE(load["cores"].get<int>(), 1);
  EXPECT_GT(load["cores_busy"].get<double>(), 0.0) << "it encodes 30 JPEG frames a second";
  EXPECT_GT(load["window_s"].get<double>(), 0.0);
  const json m1 = room_of(load, "m-01");
  EXPECT_EQ(m1["target_fps"], 30);
  EXPECT_EQ(m1["viewers"], 1);
  EXPECT_EQ(m1["server_viewers"], 1);
  EXPECT_EQ(room_of(load, "m-02")["target_fps"], 0) << "unwatched: nothing to keep up";
  EXPECT_EQ(room_of(load, "m-02")["behind"], false);
  EXPECT_EQ(load["keeping_up"], load["rooms_behind"] == 0);

  // the viewer draws in its browser now: the room is watched, not drawn by the server
  ASSERT_TRUE(student->send_text(R"({"type":"view","render":"browser"})"));
  ASSERT_TRUE(student->read_type("view", 5s));
  load = teacher.load("m");
  EXPECT_EQ(load["rooms_watched"], 1);
  EXPECT_EQ(load["rooms_drawing"], 0) << load.dump();
  EXPECT_EQ(room_of(load, "m-01")["server_viewers"], 0);

  // a still scene has no frame rate to keep
  ASSERT_EQ(http(port, "PATCH", "/api/rooms/m-01/params", R"({"animation":{"playing":false}})",
                 bearer(kAdmin))
                .status,
            200);
  EXPECT_EQ(room_of(teacher.load("m"), "m-01")["target_fps"], 0);
}

}  // namespace
}  // namespace litstream::itest
