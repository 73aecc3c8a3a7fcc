// The REST API of a real server: health, metrics, params (GET/PATCH/PUT), schema, rooms,
// static files, and every error status (400 with path, 404, 405 + Allow, 413, 415, 431, 429).
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>

#include "clients.hpp"
#include "server_process.hpp"

namespace litstream::itest {
namespace {

const std::vector<std::pair<std::string, std::string>> kMergePatch{
    {"Content-Type", "application/merge-patch+json"}};
const std::vector<std::pair<std::string, std::string>> kJson{{"Content-Type", "application/json"}};

TEST(ServerHttp, HealthzReportsRendererAndUptime) {
  ServerProcess server;
  const auto r = http(server.port(), "GET", "/healthz");
  ASSERT_EQ(r.status, 200);
  EXPECT_NE(r.header("content-type").find("application/json"), std::string::npos);
  const auto j = r.json();
  EXPECT_EQ(j["status"], "ok");
  EXPECT_FALSE(j["gl_renderer"].get<std::string>().empty());
  EXPECT_FALSE(j["egl_path"].get<std::string>().empty());
  EXPECT_GE(j["uptime_seconds"].get<double>(), 0.0);
}

TEST(ServerHttp, MetricsArePrometheusText) {
  ServerProcess server;
  ASSERT_EQ(http(server.port(), "GET", "/api/frame.jpg?t=0").status, 200);
  const auto r = http(server.port(), "GET", "/metrics");
  ASSERT_EQ(r.status, 200);
  EXPECT_EQ(r.header("content-type").rfind("text/plain", 0), 0u);
  EXPECT_GE(metric(r.body, "litstream_frames_rendered_total"), 1.0);
  EXPECT_GE(metric(r.body, "litstream_frames_encoded_total"), 1.0);
  EXPECT_GE(metric(r.body, "litstream_frames_dropped_total{reason=\"superseded\"}"), 0.0);
  EXPECT_GE(metric(r.body, "litstream_frames_sent_total{transport=\"ws\"}"), 0.0);
  EXPECT_GE(metric(r.body, "litstream_render_seconds_count"), 1.0);
  EXPECT_GE(metric(r.body, "litstream_encode_seconds_bucket{le=\"+Inf\"}"), 1.0);
  EXPECT_GE(metric(r.body, "litstream_viewers{transport=\"ws\"}"), 0.0);
  EXPECT_GE(metric(r.body, "litstream_bytes_sent_total"), 0.0);
}

TEST(ServerHttp, ParamsGetPatchPut) {
  ServerProcess server;
  const auto get = http(server.port(), "GET", "/api/params");
  ASSERT_EQ(get.status, 200);
  const int v0 = std::stoi(get.header("x-litstream-version"));
  EXPECT_DOUBLE_EQ(get.json()["light"]["ambient"][0].get<double>(), 0.2);

  const auto patch = http(server.port(), "PATCH", "/api/params",
                          R"({"light":{"ambient":[0.5,0.6,0.7]}})", kMergePatch);
  ASSERT_EQ(patch.status, 200) << patch.body;
  EXPECT_EQ(std::stoi(patch.header("x-litstream-version")), v0 + 1);
  EXPECT_DOUBLE_EQ(patch.json()["light"]["ambient"][1].get<double>(), 0.6);
  EXPECT_DOUBLE_EQ(patch.json()["material"]["shininess"].get<double>(), 32.0);
  EXPECT_DOUBLE_EQ(
      http(server.port(), "GET", "/api/params").json()["light"]["ambient"][2].get<double>(), 0.7);

  // application/json is accepted for PATCH too
  ASSERT_EQ(http(server.port(), "PATCH", "/api/params", R"({"shading":"fragment"})", kJson).status,
            200);

  // PUT: a whole document over the defaults, so the ambient light is back to 0.2
  const auto put =
      http(server.port(), "PUT", "/api/params", R"({"material":{"shininess":64}})", kJson);
  ASSERT_EQ(put.status, 200) << put.body;
  EXPECT_EQ(std::stoi(put.header("x-litstream-version")), v0 + 3);
  EXPECT_DOUBLE_EQ(put.json()["material"]["shininess"].get<double>(), 64.0);
  EXPECT_DOUBLE_EQ(put.json()["light"]["ambient"][0].get<double>(), 0.2);
  EXPECT_EQ(put.json()["shading"], "vertex");

  const auto schema = http(server.port(), "GET", "/api/schema");
  ASSERT_EQ(schema.status, 200);
  EXPECT_TRUE(schema.json().contains("properties"));
}

TEST(ServerHttp, InvalidParamsAre400WithPathAndNothingIsHalfApplied) {
  ServerProcess server;
  const auto before = http(server.port(), "GET", "/api/params");
  const auto bad =
      http(server.port(), "PATCH", "/api/params",
           R"({"material":{"shininess":10},"light":{"ambient":[2,0,0]}})", kMergePatch);
  ASSERT_EQ(bad.status, 400);
  EXPECT_EQ(bad.json()["path"].get<std::string>().rfind("/light/ambient", 0), 0u) << bad.body;
  EXPECT_FALSE(bad.json()["error"].get<std::string>().empty());
  const auto after = http(server.port(), "GET", "/api/params");
  EXPECT_EQ(after.body, before.body);
  EXPECT_EQ(after.header("x-litstream-version"), before.header("x-litstream-version"));

  const auto malformed = http(server.port(), "PATCH", "/api/params", R"({"light":)", kMergePatch);
  ASSERT_EQ(malformed.status, 400);
  EXPECT_TRUE(malformed.json().contains("error"));
  EXPECT_TRUE(malformed.json().contains("path"));

  const auto unknown = http(server.port(), "PUT", "/api/params", R"({"lihgt":{}})", kJson);
  ASSERT_EQ(unknown.status, 400);
  EXPECT_EQ(unknown.json()["path"], "/lihgt");
  EXPECT_EQ(http(server.port(), "GET", "/api/params").body, before.body);
}

TEST(ServerHttp, WrongContentTypeIs415) {
  ServerProcess server;
  const auto r = http(server.port(), "PATCH", "/api/params", R"({"shading":"fragment"})",
                      {{"Content-Type", "text/plain"}});
  ASSERT_EQ(r.status, 415);
  EXPECT_NE(r.json()["error"].get<std::string>().find("merge-patch+json"), std::string::npos);
  EXPECT_EQ(http(server.port(), "PUT", "/api/params", "{}").status, 415);  // no Content-Type
  EXPECT_EQ(http(server.port(), "GET", "/api/params").json()["shading"], "vertex");
}

TEST(ServerHttp, UnknownPathsAre404) {
  ServerProcess server;
  for (const char* target : {"/api/nothing", "/api/rooms/abc/nothing", "/no-such-file.html"}) {
    const auto r = http(server.port(), "GET", target);
    ASSERT_EQ(r.status, 404) << target;
    EXPECT_FALSE(r.json()["error"].get<std::string>().empty());
    EXPECT_EQ(r.json()["path"], "");
  }
}

TEST(ServerHttp, WrongMethodIs405WithAllow) {
  ServerProcess server;
  auto r = http(server.port(), "POST", "/api/params", "{}", kJson);
  ASSERT_EQ(r.status, 405);
  EXPECT_EQ(r.header("allow"), "GET, PATCH, PUT");
  r = http(server.port(), "DELETE", "/healthz");
  ASSERT_EQ(r.status, 405);
  EXPECT_EQ(r.header("allow"), "GET");
  r = http(server.port(), "POST", "/");
  ASSERT_EQ(r.status, 405);
  EXPECT_EQ(r.header("allow"), "GET, HEAD");
  EXPECT_TRUE(r.json().contains("error"));
}

TEST(ServerHttp, BodyOver64KiBIs413) {
  ServerProcess server;
  std::string big = R"({"shading":")" + std::string(70 * 1024, 'x') + R"("})";
  const auto r = http(server.port(), "PATCH", "/api/params", big, kMergePatch);
  ASSERT_EQ(r.status, 413);
  EXPECT_TRUE(r.json().contains("error"));
  // the server keeps serving
  EXPECT_EQ(http(server.port(), "GET", "/healthz").status, 200);
}

TEST(ServerHttp, OversizedHeadersAre431) {
  ServerProcess server;
  const std::string request =
      "GET /healthz HTTP/1.1\r\nHost: x\r\nX-Big: " + std::string(16 * 1024, 'a') + "\r\n\r\n";
  const auto r = http_raw(server.port(), request);
  ASSERT_EQ(r.status, 431);
  EXPECT_TRUE(r.json().contains("error"));
  EXPECT_EQ(http(server.port(), "GET", "/healthz").status, 200);
}

TEST(ServerHttp, MalformedRequestIs400) {
  ServerProcess server;
  const auto r = http_raw(server.port(), "GET /healthz HTTP/1.1\r\nHost x\r\n\r\n");
  EXPECT_EQ(r.status, 400);
  EXPECT_EQ(http(server.port(), "GET", "/healthz").status, 200);
}

TEST(ServerHttp, RoomsAreCreatedOnFirstUseUpToTheLimit) {
  ServerProcess server({"--max-rooms", "3"});
  ASSERT_EQ(http(server.port(), "PATCH", "/api/rooms/room-a/params",
                 R"({"material":{"shininess":77}})", kMergePatch)
                .status,
            200);
  ASSERT_EQ(http(server.port(), "GET", "/api/rooms/b2/params").status, 200);
  // rooms are independent
  EXPECT_DOUBLE_EQ(
      http(server.port(), "GET", "/api/params").json()["material"]["shininess"].get<double>(),
      32.0);
  EXPECT_DOUBLE_EQ(http(server.port(), "GET", "/api/rooms/room-a/params")
                       .json()["material"]["shininess"]
                       .get<double>(),
                   77.0);
  const auto full = http(server.port(), "GET", "/api/rooms/third/params");
  ASSERT_EQ(full.status, 429);
  EXPECT_NE(full.json()["error"].get<std::string>().find("3"), std::string::npos);
  for (const char* bad : {"/api/rooms/Upper/params", "/api/rooms/a_b/params",
                          "/api/rooms/aaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaa/params"}) {
    const auto r = http(server.port(), "GET", bad);
    EXPECT_EQ(r.status, 400) << bad;
  }
  const auto list = http(server.port(), "GET", "/api/rooms");
  ASSERT_EQ(list.status, 200);
  std::vector<std::string> names;
  const auto doc = list.json();
  for (const auto& r : doc["rooms"]) {
    names.push_back(r["name"]);
    EXPECT_TRUE(r.contains("viewers"));
    EXPECT_TRUE(r.contains("fps"));
  }
  EXPECT_EQ(names, (std::vector<std::string>{"b2", "default", "room-a"}));
}

TEST(ServerHttp, OptionsComeFromTheEnvironment) {
  ServerProcess server({}, {{"LITSTREAM_MAX_ROOMS", "1"}});
  EXPECT_EQ(http(server.port(), "GET", "/api/params").status, 200);
  EXPECT_EQ(http(server.port(), "GET", "/api/rooms/other/params").status, 429);
  const auto [status, out] = run_command({LITSTREAM_BINARY, "serve", "--help"});
  EXPECT_EQ(status, 0);
  EXPECT_NE(out.find("--port"), std::string::npos);
  EXPECT_NE(out.find("LITSTREAM_"), std::string::npos);
}

TEST(ServerHttp, StaticFilesAreServedSafely) {
  namespace fs = std::filesystem;
  const fs::path base = fs::temp_directory_path() / ("litstream-web-" + std::to_string(::getpid()));
  fs::remove_all(base);
  fs::create_directories(base / "root" / "js");
  std::ofstream(base / "root" / "index.html") << "<!doctype html><title>t</title>";
  std::ofstream(base / "root" / "js" / "app.js") << "export const x = 1;";
  std::ofstream(base / "root" / "style.css") << "body{}";
  std::ofstream(base / "secret.txt") << "TOP-SECRET-CONTENT";
  fs::create_symlink(base / "secret.txt", base / "root" / "link.txt");
  {
    ServerProcess server({"--web-root", (base / "root").string()});
    auto r = http(server.port(), "GET", "/");
    ASSERT_EQ(r.status, 200);
    EXPECT_EQ(r.header("content-type").rfind("text/html", 0), 0u);
    EXPECT_EQ(r.body, "<!doctype html><title>t</title>");
    // The page may load only from its own origin, and never be framed elsewhere.
    EXPECT_NE(r.header("content-security-policy").find("default-src 'self'"), std::string::npos);
    EXPECT_NE(r.header("content-security-policy").find("frame-ancestors 'none'"),
              std::string::npos);
    EXPECT_EQ(r.header("x-content-type-options"), "nosniff");
    EXPECT_EQ(r.header("referrer-policy"), "no-referrer");
    EXPECT_EQ(http(server.port(), "GET", "/nope").header("x-content-type-options"), "nosniff");
    // Every answer, also those not made by the request handlers: a streamed MJPEG answer,
    // a WebSocket handshake, a refusal of the parser.
    const std::vector<std::pair<std::string, std::string>> upgrade{{"Upgrade", "websocket"},
                                                                   {"Connection", "Upgrade"},
                                                                   {"Sec-WebSocket-Version", "13"},
                                                                   {"Sec-WebSocket-Key",
                                                                    "dGhlIHNhbXBsZSBub25jZQ=="}};
    const HttpResult answers[] = {
        http_header(server.port(), "/stream.mjpg"), http_header(server.port(), "/ws", upgrade),
        http(server.port(), "GET", "/", "", {{"X-Big", std::string(9000, 'a')}})};
    const int statuses[] = {200, 101, 431};
    for (std::size_t i = 0; i < std::size(answers); ++i) {
      const auto& a = answers[i];
      EXPECT_EQ(a.status, statuses[i]);
      EXPECT_EQ(a.header("server").rfind("litstream/", 0), 0u) << statuses[i];
      EXPECT_NE(a.header("content-security-policy").find("default-src 'self'"), std::string::npos)
          << statuses[i];
      EXPECT_EQ(a.header("x-content-type-options"), "nosniff") << statuses[i];
      EXPECT_EQ(a.header("referrer-policy"), "no-referrer") << statuses[i];
      EXPECT_EQ(a.header("x-frame-options"), "DENY") << statuses[i];
    }
    EXPECT_EQ(answers[0].header("content-type").rfind("multipart/x-mixed-replace", 0), 0u);
    r = http(server.port(), "GET", "/js/app.js");
    ASSERT_EQ(r.status, 200);
    EXPECT_EQ(r.header("content-type").rfind("text/javascript", 0), 0u);
    EXPECT_EQ(http(server.port(), "GET", "/style.css").header("content-type").rfind("text/css", 0),
              0u);
    r = http(server.port(), "HEAD", "/style.css");
    EXPECT_EQ(r.status, 200);
    for (const char* evil :
         {"/../secret.txt", "/js/../../secret.txt", "/%2e%2e/secret.txt", "/%2E%2E%2fsecret.txt",
          "/index.html%00.js", "/link.txt", "/js/%2e%2e/%2e%2e/secret.txt"}) {
      r = http(server.port(), "GET", evil);
      EXPECT_TRUE(r.status == 400 || r.status == 404) << evil << " -> " << r.status;
      EXPECT_EQ(r.body.find("TOP-SECRET-CONTENT"), std::string::npos) << evil;
    }
  }
  fs::remove_all(base);
}

}  // namespace
}  // namespace litstream::itest
