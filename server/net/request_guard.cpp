#include "net/request_guard.hpp"

#include <algorithm>
#include <cstdio>

#include "log.hpp"
#include "net/responses.hpp"

namespace litstream::net {

namespace {

std::optional<std::string_view> header(const Request& req, http::field name) {
  const auto it = req.find(name);
  if (it == req.end()) return std::nullopt;
  return std::string_view(it->value().data(), it->value().size());
}

bool changes_state(const Request& req, const Route& route) {
  const auto m = req.method();
  if (m == http::verb::get)
    return (route.resource == Resource::WebSocket || route.resource == Resource::ClassStream) &&
           websocket::is_upgrade(req);
  return m != http::verb::head && m != http::verb::options;
}

Response cross_origin_refusal(const Request& req, std::string_view origin) {
  return json_error(reply_to(req), http::status::forbidden,
                    "a page from " + std::string(origin) +
                        " may not change this server or open its WebSocket; start the server "
                        "with --allow-origin " +
                        std::string(origin) + " to allow it");
}

Response preflight_answer(const Request& req, const std::string& origin) {
  Response res = empty_response(reply_to(req), http::status::no_content);
  res.set(http::field::access_control_allow_methods, "GET, HEAD, PATCH, PUT, POST, DELETE");
  res.set(http::field::access_control_allow_headers, "Content-Type, Authorization");
  res.set(http::field::access_control_max_age, "600");
  add_cors_headers(res, origin);
  return res;
}

// --patch-rate's wait for one change: a client a trusted proxy named has a bucket of its own,
// whichever connection its request came on; any other request takes the connection's.
std::chrono::milliseconds change_wait(ServerState& state, RateLimiter& connection,
                                      const ClientAddress& client) {
  const auto now = RateLimiter::Clock::now();
  if (client.source == ClientAddress::Source::Forwarded)
    return state.take_proxied_change(client.address, now);
  if (connection.try_take(now)) return std::chrono::milliseconds(0);
  return connection.retry_after(now);
}

}  // namespace

std::string rate_limit_message(double rate, std::string_view what, std::string_view per) {
  char buf[200];
  std::snprintf(buf, sizeof buf, "rate limited: at most %g %.*s a second %.*s", rate,
                static_cast<int>(what.size()), what.data(), static_cast<int>(per.size()),
                per.data());
  return buf;
}

void add_cors_headers(Response& res, const std::string& origin) {
  if (origin.empty()) return;
  res.set(http::field::access_control_allow_origin, origin);
  res.set(http::field::access_control_expose_headers,
          "X-Litstream-Version, X-Litstream-Time, Retry-After");
  res.set(http::field::vary, "Origin");
}

GuardResult guard_request(ServerState& state, const Route& route, const Request& req,
                          RateLimiter& limiter, const ClientAddress& client) {
  GuardResult g;
  const auto origin = header(req, http::field::origin);
  const auto verdict =
      state.config().origins.check(origin, header(req, http::field::host).value_or(""));
  if (verdict == OriginPolicy::Verdict::Allowed) g.cors_origin = std::string(*origin);

  const bool preflight = req.method() == http::verb::options && origin &&
                         header(req, http::field::access_control_request_method);
  if (preflight && verdict == OriginPolicy::Verdict::Allowed) {
    g.answer = preflight_answer(req, g.cors_origin);
    return g;
  }
  if (verdict == OriginPolicy::Verdict::Refused && (preflight || changes_state(req, route))) {
    state.metrics().refuse(stream::Refusal::CrossOrigin);
    log::debug("http", "refused " + std::string(req.method_string()) + " " + route.path +
                           " from a page of another origin: " + std::string(*origin));
    g.answer = cross_origin_refusal(req, *origin);
    return g;
  }
  const bool limited_request = changes_state(req, route) && route.resource != Resource::WebSocket &&
                               route.resource != Resource::ClassStream;
  const auto wait =
      limited_request ? change_wait(state, limiter, client) : std::chrono::milliseconds(0);
  if (wait.count() > 0) {
    state.metrics().refuse(stream::Refusal::RateLimited);
    const bool proxied = client.source == ClientAddress::Source::Forwarded;
    Response res =
        json_error(reply_to(req), http::status::too_many_requests,
                   rate_limit_message(state.config().patch_rate, "changes",
                                      proxied ? "from one client" : "on one connection"));
    const auto seconds = std::max<long long>(1, (wait.count() + 999) / 1000);
    res.set(http::field::retry_after, std::to_string(seconds));
    add_cors_headers(res, g.cors_origin);
    g.answer = std::move(res);
  }
  return g;
}

}  // namespace litstream::net
