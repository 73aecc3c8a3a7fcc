// Same-origin by default and per-connection rate limits, on a real server:
//  - a page of another origin cannot change parameters or rooms, nor open the WebSocket;
//    the server's own page, clients without an Origin (curl) and --allow-origin pages can;
//    listed pages get CORS answers (preflight, Access-Control-Allow-Origin);
//  - beyond --patch-rate a second, REST changes on one connection get 429 with Retry-After,
//    WebSocket messages are dropped with one "rate limited" error; nothing changes then, and
//    the connection works again once the limit allows.
#include <gtest/gtest.h>

#include <thread>

#include "clients.hpp"
#include "server_process.hpp"

namespace litstream::itest {
namespace {

using Headers = std::vector<std::pair<std::string, std::string>>;

const std::string kShininess = R"({"material":{"shininess":48}})";

std::string shininess_patch(int value) {
  return R"({"material":{"shininess":)" + std::to_string(value) + "}}";
}

std::string version_of(std::uint16_t port, const std::string& room = "default") {
  const auto r =
      http(port, "GET", room == "default" ? "/api/params" : "/api/rooms/" + room + "/params");
  return r.header("x-litstream-version");
}

Headers json_from(const std::string& origin) {
  return {{"Content-Type", "application/json"}, {"Origin", origin}};
}

std::string upgrade_request(const std::string& origin) {
  return "GET /ws HTTP/1.1\r\nHost: 127.0.0.1\r\nConnection: Upgrade\r\nUpgrade: websocket\r\n"
         "Sec-WebSocket-Version: 13\r\nSec-WebSocket-Key: dGhlIHNhbXBsZSBub25jZQ==\r\nOrigin: " +
         origin + "\r\n\r\n";
}

TEST(OriginCheck, PagesOfOtherOriginsChangeNothing) {
  ServerProcess server;
  const auto port = server.port();
  const std::string before = version_of(port);

  auto r = http(port, "PATCH", "/api/params", kShininess, json_from("http://evil.example"));
  EXPECT_EQ(r.status, 403);
  EXPECT_NE(r.json()["error"].get<std::string>().find("--allow-origin http://evil.example"),
            std::string::npos)
      << r.body;
  EXPECT_TRUE(r.header("access-control-allow-origin").empty());
  EXPECT_EQ(http(port, "PUT", "/api/params", "{}", json_from("http://evil.example")).status, 403);
  EXPECT_EQ(http(port, "PATCH", "/api/params", kShininess, json_from("null")).status, 403);
  EXPECT_EQ(http(port, "POST", "/api/rooms", R"({"name":"stolen"})",
                 json_from("http://evil.example"))
                .status,
            403);
  EXPECT_EQ(http(port, "GET", "/api/rooms/stolen").status, 404) << "the room was not created";
  EXPECT_EQ(http(port, "POST", "/api/rooms", R"({"name":"kept"})",
                 {{"Content-Type", "application/json"}})
                .status,
            201);
  EXPECT_EQ(http(port, "DELETE", "/api/rooms/kept", "", {{"Origin", "http://evil.example"}}).status,
            403);
  EXPECT_EQ(http(port, "GET", "/api/rooms/kept").status, 200) << "the room was not deleted";
  // A preflight from an unlisted page is refused, so the browser never sends the change.
  EXPECT_EQ(http(port, "OPTIONS", "/api/params", "",
                 {{"Origin", "http://evil.example"}, {"Access-Control-Request-Method", "PATCH"}})
                .status,
            403);

  // The WebSocket both reads and changes the scene: another origin cannot open it.
  EXPECT_EQ(http_raw(port, upgrade_request("http://evil.example")).status, 403);
  EXPECT_THROW(WsClient(port, "/ws", 0, {{"Origin", "http://evil.example"}}), std::runtime_error);
  EXPECT_EQ(version_of(port), before) << "no parameter changed";

  // Reading is harmless (without CORS headers the browser keeps the answer from the page).
  r = http(port, "GET", "/api/params", "", {{"Origin", "http://evil.example"}});
  EXPECT_EQ(r.status, 200);
  EXPECT_TRUE(r.header("access-control-allow-origin").empty());

  const auto metrics = http(port, "GET", "/metrics").body;
  EXPECT_EQ(metric(metrics, "litstream_refused_total{limit=\"cross_origin\"}"), 8.0) << metrics;
}

TEST(OriginCheck, TheServersOwnPageAndClientsWithoutAPageMayChange) {
  ServerProcess server;
  const auto port = server.port();
  const std::string self = "http://127.0.0.1:" + std::to_string(port);
  const Headers same = {{"Content-Type", "application/json"},
                        {"Origin", self},
                        {"Host", "127.0.0.1:" + std::to_string(port)}};
  EXPECT_EQ(http(port, "PATCH", "/api/params", shininess_patch(40), same).status, 200);
  EXPECT_EQ(http(port, "PATCH", "/api/params", shininess_patch(41),
                 {{"Content-Type", "application/json"}})
                .status,
            200);
  // A page served under another name of this server (Host says which) is its own page too.
  EXPECT_EQ(http(port, "PATCH", "/api/params", shininess_patch(42),
                 {{"Content-Type", "application/json"},
                  {"Origin", "https://class.example"},
                  {"Host", "class.example"}})
                .status,
            200);
  WsClient ws(port, "/ws", 0, {{"Origin", self}, {"Host", "127.0.0.1:" + std::to_string(port)}});
  ASSERT_TRUE(ws.read_type("params", 5s));
  ASSERT_TRUE(ws.send_text(R"({"type":"params","patch":{"material":{"shininess":43}}})"));
  const auto p = ws.read_type("params", 5s);
  ASSERT_TRUE(p);
  EXPECT_EQ((*p)["params"]["material"]["shininess"], 43);
}

TEST(OriginCheck, AllowOriginListsPagesAndAnswersTheirPreflight) {
  ServerProcess server({"--allow-origin", "https://lecture.example, http://localhost:9000"});
  const auto port = server.port();
  auto r = http(port, "OPTIONS", "/api/params", "",
                {{"Origin", "https://lecture.example"},
                 {"Access-Control-Request-Method", "PATCH"},
                 {"Access-Control-Request-Headers", "content-type, authorization"}});
  EXPECT_EQ(r.status, 204);
  EXPECT_EQ(r.header("access-control-allow-origin"), "https://lecture.example");
  EXPECT_NE(r.header("access-control-allow-methods").find("PATCH"), std::string::npos);
  EXPECT_NE(r.header("access-control-allow-headers").find("Authorization"), std::string::npos);

  r = http(port, "PATCH", "/api/params", kShininess, json_from("https://lecture.example"));
  EXPECT_EQ(r.status, 200);
  EXPECT_EQ(r.header("access-control-allow-origin"), "https://lecture.example");
  EXPECT_EQ(r.header("vary"), "Origin");
  EXPECT_EQ(r.json()["material"]["shininess"], 48);
  r = http(port, "GET", "/api/frame.jpg", "", {{"Origin", "https://lecture.example"}});
  EXPECT_EQ(r.status, 200);
  EXPECT_EQ(r.header("access-control-allow-origin"), "https://lecture.example");

  WsClient ws(port, "/ws", 0, {{"Origin", "http://localhost:9000"}});
  EXPECT_TRUE(ws.read_type("params", 5s));
  EXPECT_EQ(http_raw(port, upgrade_request("https://lecture.example:8443")).status, 403)
      << "another port";
  EXPECT_EQ(
      http(port, "PATCH", "/api/params", kShininess, json_from("http://lecture.example")).status,
      403)
      << "another scheme";
}

TEST(OriginCheck, BadOptionsAreStartupErrors) {
  const auto [status, out] =
      run_command({LITSTREAM_BINARY, "serve", "--port", "0", "--allow-origin", "lecture.example"});
  EXPECT_EQ(status, 2);
  const auto [status2, out2] =
      run_command({LITSTREAM_BINARY, "serve", "--port", "0", "--patch-rate", "-1"});
  EXPECT_EQ(status2, 2);
}

TEST(RateLimit, RestChangesBeyondTheRateGet429OnThatConnectionOnly) {
  ServerProcess server({"--patch-rate", "5"});
  const auto port = server.port();
  HttpConnection conn(port);
  const Headers json = {{"Content-Type", "application/json"}};
  // The bucket holds 5 and refills at 5 a second, so a slow machine (a sanitizer build) may get
  // one more change through for every 200 ms the burst takes: count them, do not assume none.
  const auto burst_start = std::chrono::steady_clock::now();
  int accepted = 0;
  HttpResult r;
  for (int i = 0; i < 40; ++i) {
    r = conn.request("PATCH", "/api/params", shininess_patch(20 + i), json);
    if (r.status != 200) break;
    ++accepted;
  }
  const double burst_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - burst_start).count();
  ASSERT_EQ(r.status, 429) << "after " << accepted << " changes: " << r.body;
  EXPECT_GE(accepted, 5) << "the burst";
  EXPECT_LE(accepted, 5 + static_cast<int>(burst_s * 5) + 1) << "more than 5 + 5/s in " << burst_s;
  EXPECT_NE(r.json()["error"].get<std::string>().find("rate limited"), std::string::npos) << r.body;
  EXPECT_GE(std::stoi(r.header("retry-after")), 1);
  EXPECT_EQ(http(port, "GET", "/api/params").json()["material"]["shininess"], 20 + accepted - 1)
      << "the refused change was not applied";
  // Reading is not limited, and other connections have their own budget.
  for (int i = 0; i < 20; ++i) ASSERT_EQ(conn.request("GET", "/api/params").status, 200) << i;
  EXPECT_EQ(http(port, "PATCH", "/api/params", shininess_patch(30), json).status, 200);
  // After Retry-After the connection may change again.
  std::this_thread::sleep_for(std::chrono::seconds(std::stoi(r.header("retry-after"))));
  EXPECT_EQ(conn.request("PATCH", "/api/params", shininess_patch(31), json).status, 200);
  const auto metrics = http(port, "GET", "/metrics").body;
  EXPECT_EQ(metric(metrics, "litstream_refused_total{limit=\"rate_limited\"}"), 1.0);
}

TEST(RateLimit, WebSocketFloodIsDroppedWithOneErrorAndTheConnectionStaysUsable) {
  ServerProcess server({"--patch-rate", "10"});
  const auto port = server.port();
  WsClient ws(port, "/ws");
  const auto first = ws.read_type("params", 5s);
  ASSERT_TRUE(first);
  const int v0 = (*first)["version"];
  constexpr int kFlood = 60;
  for (int i = 0; i < kFlood; ++i)
    ASSERT_TRUE(ws.send_text(R"({"type":"params","patch":)" + shininess_patch(100 + i) + "}"));
  const auto e = ws.read_type("error", 5s);
  ASSERT_TRUE(e);
  EXPECT_NE((*e)["error"].get<std::string>().find("rate limited"), std::string::npos) << e->dump();
  ASSERT_TRUE(e->contains("retry_after_ms"));
  EXPECT_GT((*e)["retry_after_ms"].get<int>(), 0);
  EXPECT_LE((*e)["retry_after_ms"].get<int>(), 101);
  EXPECT_FALSE(ws.read_type("error", 500ms))
      << "one error for the whole excess, not one per message";
  EXPECT_FALSE(ws.closed());

  const int applied = std::stoi(version_of(port)) - v0;
  EXPECT_GE(applied, 10) << "the burst was applied";
  EXPECT_LT(applied, kFlood / 2) << "the excess was dropped";
  const auto metrics = http(port, "GET", "/metrics").body;
  EXPECT_EQ(metric(metrics, "litstream_refused_total{limit=\"rate_limited\"}"), kFlood - applied);

  // A second flood more than a second later is told again.
  std::this_thread::sleep_for(1100ms);
  for (int i = 0; i < kFlood; ++i)
    ASSERT_TRUE(ws.send_text(R"({"type":"params","patch":)" + shininess_patch(200 + i) + "}"));
  ASSERT_TRUE(ws.read_type("error", 5s)) << "a later flood gets its own error";

  std::this_thread::sleep_for(1100ms);
  ASSERT_TRUE(ws.send_text(R"({"type":"params","patch":{"material":{"shininess":7}}})"));
  for (;;) {  // broadcasts of the flood's accepted changes come first
    const auto p = ws.read_type("params", 5s);
    ASSERT_TRUE(p);
    if ((*p)["params"]["material"]["shininess"] == 7) break;
  }
}

}  // namespace
}  // namespace litstream::itest
