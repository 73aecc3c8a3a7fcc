// The checks an HTTP request passes before its handler runs, per connection:
//  - origin: state changes (any method but GET/HEAD/OPTIONS) and the WebSocket upgrade only
//    from the server's own page, a page listed with --allow-origin, or no page at all (curl);
//    a CORS preflight (OPTIONS) from a listed page is answered here;
//  - rate: at most --patch-rate state changes a second on one connection (429 beyond), or
//    from one client when a trusted proxy named it (its requests share proxy connections).
// Include only from net/*.cpp.
#pragma once

#include <optional>
#include <string>

#include "net/client_address.hpp"
#include "net/http_types.hpp"
#include "net/rate_limiter.hpp"
#include "net/routes.hpp"
#include "net/server_state.hpp"

namespace litstream::net {

struct GuardResult {
  std::optional<Response> answer;  // set: send this instead of running the handler
  std::string cors_origin;         // set: a listed page; its answers carry CORS headers
};

GuardResult guard_request(ServerState& state, const Route& route, const Request& req,
                          RateLimiter& limiter, const ClientAddress& client);

// Access-Control-Allow-Origin for a listed page (no-op when `origin` is empty).
void add_cors_headers(Response& res, const std::string& origin);

// "rate limited: ..." as said to a client over `rate` messages or changes a second `per`
// connection or client.
std::string rate_limit_message(double rate, std::string_view what,
                               std::string_view per = "on one connection");

}  // namespace litstream::net
