// The REST handlers: /healthz, /metrics, /api/params|schema|frame.jpg|rooms and static files.
// A handler answers through `send`, at once or later (frame.jpg waits for the render thread).
#pragma once

#include <functional>
#include <string_view>

#include "net/http_types.hpp"
#include "net/routes.hpp"
#include "net/server_state.hpp"

namespace litstream::net {

using Send = std::function<void(Response&&)>;

// `client`: the address the request came from (the auth throttle counts per address).
void handle_request(ServerState& state, const Route& route, Request&& req, Send send,
                    std::string_view client);

// 400 for a bad room name, 429 when no room can be created; nullptr then, with `error` set.
std::shared_ptr<stream::Room> room_for(ServerState& state, const Route& route, const Request& req,
                                       std::optional<Response>& error);

}  // namespace litstream::net
