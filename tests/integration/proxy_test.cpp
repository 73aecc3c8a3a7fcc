// Real client addresses behind a proxy (--trusted-proxy, docs/classroom.md), on a real server:
// the test client is the proxy when the server trusts 127.0.0.1, and the student it carries is
// the X-Forwarded-For or Forwarded header it sends. Guessing tokens through the proxy slows
// only the guesser, a header from an untrusted peer changes nothing, --patch-rate counts each
// student behind the proxy, and the log names the student.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <functional>
#include <string>
#include <utility>
#include <vector>

#include "clients.hpp"
#include "server_process.hpp"

namespace litstream::itest {
namespace {

namespace fs = std::filesystem;
using Headers = std::vector<std::pair<std::string, std::string>>;
using nlohmann::json;

const std::string kAdmin = "proxy-Admin-3e8d1c";
const std::string kToken = "0042";
const std::string kWrong = "9999";

Headers with(Headers headers, const std::string& token) {
  headers.emplace_back("Content-Type", "application/json");
  if (!token.empty()) headers.emplace_back("Authorization", "Bearer " + token);
  return headers;
}

Headers xff(const std::string& client) { return {{"X-Forwarded-For", client}}; }
Headers forwarded(const std::string& client) { return {{"Forwarded", "for=" + client}}; }

// A server in admin mode with the protected room "target" (token 0042). No --patch-rate: the
// guesses below measure the auth throttle alone.
std::vector<std::string> throttle_args(std::vector<std::string> args) {
  args.insert(args.end(), {"--patch-rate", "0"});
  return args;
}

void make_target(std::uint16_t port) {
  const auto r = http(port, "POST", "/api/rooms",
                      json{{"name", "target"}, {"token", kToken}}.dump(), with({}, kAdmin));
  ASSERT_EQ(r.status, 201) << r.body;
}

HttpResult change_target(std::uint16_t port, const std::string& token, const Headers& from) {
  return http(port, "PATCH", "/api/rooms/target/params", R"({"shading":"fragment"})",
              with(from, token));
}

// Wrong tokens as `claim(i)` says until the auth throttle answers 429: false if it never did.
bool guess_until_slowed(std::uint16_t port, const std::function<Headers(int)>& claim) {
  for (int i = 0; i < 40; ++i) {
    const auto r = change_target(port, kWrong, claim(i));
    if (r.status == 429) {
      EXPECT_NE(r.body.find("too many wrong tokens"), std::string::npos) << r.body;
      return true;
    }
    EXPECT_EQ(r.status, 403) << r.body;
  }
  return false;
}

// `probe`'s answer at a moment when the guesser is certainly slowed down: between two of its
// 429s. The throttle's wait is one stretch of time, so it covered the probe too, however slowly
// this machine ran; a round in which the second 429 did not come is tried again.
template <class Probe>
auto while_slowed(std::uint16_t port, const std::function<Headers(int)>& guesser, Probe probe) {
  for (int round = 0;; ++round) {
    EXPECT_TRUE(guess_until_slowed(port, guesser));
    auto answer = probe();
    if (change_target(port, kWrong, guesser(round)).status == 429 || round == 5) {
      EXPECT_LT(round, 5) << "the guesser was never slowed down around the probe";
      return answer;
    }
  }
}

// A WebSocket viewer of "target" from `from` sends the token: the "auth" reply.
json ws_auth(std::uint16_t port, const Headers& from, const std::string& token) {
  WsClient ws(port, "/api/rooms/target/ws", 0, from);
  EXPECT_TRUE(ws.send_text(json{{"type", "auth"}, {"token", token}}.dump()));
  const auto reply = ws.read_type("auth", 5s);
  return reply ? *reply : json{};
}

std::function<Headers(int)> always(Headers h) {
  return [h = std::move(h)](int) { return h; };
}

TEST(Proxy, GuessingThroughTheProxySlowsOnlyTheGuesser) {
  const std::string log =
      (fs::temp_directory_path() / ("litstream-proxy-" + std::to_string(::getpid()) + ".log"))
          .string();
  ServerProcess server(throttle_args({"--trusted-proxy", "127.0.0.1/32"}),
                       {{"LITSTREAM_ADMIN_TOKEN", kAdmin}}, log);
  const auto port = server.port();
  make_target(port);
  const auto guesser = always(xff("203.0.113.66"));

  // Another student behind the same proxy gets in at once, by REST and by WebSocket.
  EXPECT_EQ(while_slowed(port, guesser,
                         [&] { return change_target(port, kToken, xff("203.0.113.67")).status; }),
            200);
  EXPECT_EQ(while_slowed(port, guesser,
                         [&] { return ws_auth(port, xff("203.0.113.68"), kToken)["ok"]; }),
            true);
  // So do the proxy's own requests (no header): the proxy is not the guesser.
  EXPECT_EQ(while_slowed(port, guesser, [&] { return change_target(port, kToken, {}).status; }),
            200);
  // The guesser stays slowed down, even with the right token, behind a second trusted hop too,
  // and over WebSocket.
  EXPECT_EQ(while_slowed(port, guesser,
                         [&] { return change_target(port, kToken, xff("203.0.113.66")).status; }),
            429);
  EXPECT_EQ(while_slowed(
                port, guesser,
                [&] { return change_target(port, kToken, xff("203.0.113.66, 127.0.0.1")).status; }),
            429);
  const json auth =
      while_slowed(port, guesser, [&] { return ws_auth(port, xff("203.0.113.66"), kToken); });
  EXPECT_EQ(auth["ok"], false) << auth;
  EXPECT_GT(auth.value("retry_after_ms", 0), 0) << auth;

  EXPECT_EQ(server.terminate(), 0);
  const std::string text = file_text(log);
  fs::remove(log);
  EXPECT_NE(text.find("client 203.0.113.66: 6 wrong tokens in a row"), std::string::npos)
      << "the slow-down names the student, not the proxy:\n"
      << text;
  EXPECT_EQ(text.find("client 127.0.0.1: 6 wrong tokens"), std::string::npos) << text;
  EXPECT_NE(text.find("viewer 203.0.113.68 (via 127.0.0.1:"), std::string::npos) << text;
}

TEST(Proxy, ForwardedHeaderNamesTheStudentWhenChosen) {
  ServerProcess server(throttle_args(
                           {"--trusted-proxy", "127.0.0.1", "--proxy-header", "forwarded"}),
                       {{"LITSTREAM_ADMIN_TOKEN", kAdmin}});
  const auto port = server.port();
  make_target(port);
  const auto guesser = always(forwarded(R"("[2001:db8::66]:4711")"));
  EXPECT_EQ(
      while_slowed(port, guesser,
                   [&] {
                     return change_target(port, kToken, forwarded(R"("[2001:db8::67]:80")")).status;
                   }),
      200);
  // The same student on another port is the same student; an X-Forwarded-For beside it is
  // not read (the proxy passes it on from the student unchecked).
  Headers dodge = forwarded(R"("[2001:DB8:0::66]:9")");
  dodge.emplace_back("X-Forwarded-For", "198.51.100.99");
  EXPECT_EQ(while_slowed(port, guesser, [&] { return change_target(port, kToken, dodge).status; }),
            429);
}

// A server behind a proxy at 10.0.0.0/8; the guesser reaches it directly from 127.0.0.66 and
// claims another address with every request.
TEST(Proxy, SpoofedHeadersFromAnUntrustedPeerChangeNothing) {
  ServerProcess server(throttle_args({"--trusted-proxy", "10.0.0.0/8"}),
                       {{"LITSTREAM_ADMIN_TOKEN", kAdmin}});
  const auto port = server.port();
  make_target(port);
  const ClientAddress machine("127.0.0.66");
  const auto claims = [](int i) {
    Headers h = xff("198.51.100." + std::to_string(i % 250 + 1));
    h.emplace_back("Forwarded", "for=192.0.2." + std::to_string(i % 250 + 1));
    return h;
  };
  EXPECT_EQ(while_slowed(port, claims,
                         [&] { return change_target(port, kToken, xff("198.51.100.251")).status; }),
            429);
  EXPECT_EQ(while_slowed(port, claims,
                         [&] {
                           return change_target(port, kToken, forwarded("198.51.100.252")).status;
                         }),
            429);
  const json auth =
      while_slowed(port, claims, [&] { return ws_auth(port, xff("198.51.100.253"), kToken); });
  EXPECT_EQ(auth["ok"], false) << auth;
  EXPECT_GT(auth.value("retry_after_ms", 0), 0) << auth;
  // The student on their own machine: in at once.
  EXPECT_EQ(while_slowed(port, claims,
                         [&] {
                           const ClientAddress student("127.0.0.67");
                           return change_target(port, kToken, {}).status;
                         }),
            200);
}

HttpResult change_params(HttpConnection& connection, const Headers& from) {
  return connection.request("PATCH", "/api/params", R"({"shading":"fragment"})", with(from, ""));
}

// A 429 of --patch-rate that says what its budget is counted on.
void expect_rate_limited(const HttpResult& r, const std::string& per) {
  EXPECT_EQ(r.status, 429) << r.body;
  EXPECT_NE(r.body.find(per), std::string::npos) << r.body;
}

// One change a student, then none for 100 s (--patch-rate 0.01): what each gets is whose budget
// it took. Behind the proxy each student has a budget of their own, whichever pooled connection
// their request comes on.
TEST(Proxy, PatchRateCountsEachStudentBehindTheProxy) {
  ServerProcess server({"--trusted-proxy", "127.0.0.1", "--patch-rate", "0.01"});
  HttpConnection pooled(server.port());
  EXPECT_EQ(change_params(pooled, xff("203.0.113.1")).status, 200);
  expect_rate_limited(change_params(pooled, xff("203.0.113.1")), "from one client");
  EXPECT_EQ(change_params(pooled, xff("203.0.113.2")).status, 200)
      << "same connection, another student";
  HttpConnection other(server.port());
  expect_rate_limited(change_params(other, xff("203.0.113.1")), "from one client");
  EXPECT_EQ(change_params(other, xff("203.0.113.3")).status, 200);
}

// Directly connected, the limit stays the connection's: a made-up header buys no new budget.
TEST(Proxy, PatchRateOfAnUntrustedPeerIsItsConnections) {
  ServerProcess server({"--trusted-proxy", "10.0.0.0/8", "--patch-rate", "0.01"});
  HttpConnection direct(server.port());
  EXPECT_EQ(change_params(direct, xff("203.0.113.1")).status, 200);
  expect_rate_limited(change_params(direct, xff("203.0.113.2")), "on one connection");
  HttpConnection fresh(server.port());
  EXPECT_EQ(change_params(fresh, {}).status, 200);
}

TEST(Proxy, ViewersAreLoggedAsTheStudentAndUnreadableHeadersCounted) {
  const std::string log =
      (fs::temp_directory_path() / ("litstream-proxy-log-" + std::to_string(::getpid()) + ".log"))
          .string();
  ServerProcess server({"--trusted-proxy", "127.0.0.1"}, {}, log);
  const auto port = server.port();
  {
    WsClient ws(port, "/ws", 0, xff("203.0.113.9"));
    EXPECT_TRUE(ws.read_type("params", 5s));
  }
  EXPECT_EQ(http_header(port, "/stream.mjpg", xff("2001:db8::10")).status, 200);
  EXPECT_EQ(http(port, "GET", "/healthz", "", xff("not an address")).status, 200)
      << "an unreadable header never fails the request";
  EXPECT_EQ(http(port, "GET", "/healthz", "", xff("198.51.100.1")).status, 200);
  EXPECT_EQ(metric(http(port, "GET", "/metrics").body, "litstream_proxy_header_unreadable_total"),
            1.0);
  EXPECT_EQ(server.terminate(), 0);
  const std::string text = file_text(log);
  fs::remove(log);
  EXPECT_NE(text.find("viewer 203.0.113.9 (via 127.0.0.1:"), std::string::npos) << text;
  EXPECT_NE(text.find("viewer 203.0.113.9 (via 127.0.0.1:"), text.rfind("viewer 203.0.113.9"))
      << "joined and left:\n"
      << text;
  EXPECT_NE(text.find("viewer 2001:db8::10 (via 127.0.0.1:"), std::string::npos) << text;
}

}  // namespace
}  // namespace litstream::itest
