// The client of one HTTP request (a REST call, or the upgrade of a WebSocket or MJPEG viewer),
// as the auth throttle, --patch-rate and the log name it: net/client_address.hpp applied to
// the request's header from a trusted proxy. Include only from net/*.cpp.
#pragma once

#include <string>

#include "net/client_address.hpp"
#include "net/http_types.hpp"
#include "net/server_state.hpp"

namespace litstream::net {

// Per request: a proxy may carry many students' requests on one connection. An unreadable
// header is counted (litstream_proxy_header_unreadable_total) and logged at debug level.
ClientAddress request_client(ServerState& state, const asio::ip::address& peer, const Request& req);

// The client for a log line: "203.0.113.7 (via 10.0.0.5:4711)" when a proxy named it, else
// the peer's "192.0.2.1:50312".
std::string client_label(const ClientAddress& client, const tcp::endpoint& peer);

}  // namespace litstream::net
