// Who may change what, as HTTP answers: the bearer token of a request, checked by ServerState
// (room tokens, the admin token, the lock, the auth throttle of the client's address), and
// the refusal that goes back: 401, 403, 423 (locked) or 429 (slowed down, with Retry-After).
// The token itself is never part of an answer or a log line. Include only from net/*.cpp.
#pragma once

#include <optional>
#include <string>
#include <string_view>

#include "net/http_types.hpp"
#include "net/server_state.hpp"

namespace litstream::net {

// The token of "Authorization: Bearer <token>"; nullopt when there is none.
std::optional<std::string> bearer_token(const Request& req);

// The answer to a refused check (nullopt when it was Ok); `what` names the action, e.g.
// "changing room 'x'".
std::optional<Response> refusal(ServerState& state, const Request& req,
                                const ServerState::AccessCheck& check, const std::string& what);

// Changing `room`'s parameters: nullopt when allowed, else the refusal.
std::optional<Response> check_write(ServerState& state, const stream::Room& room,
                                    const Request& req, std::string_view client);
// Creating or deleting rooms: outside admin mode anyone may (nullopt), in admin mode only the
// admin.
std::optional<Response> check_admin(ServerState& state, const Request& req, std::string_view client,
                                    const std::string& what);
// The teacher's actions (locks, class actions): admin mode and the admin token, always. Outside
// admin mode: 403 saying how to start the server in it.
std::optional<Response> check_teacher(ServerState& state, const Request& req,
                                      std::string_view client, const std::string& what);

}  // namespace litstream::net
