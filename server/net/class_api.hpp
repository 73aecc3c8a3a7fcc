// The teacher's REST API (docs/classroom.md), admin mode and the admin token only:
//   POST|DELETE /api/rooms/{room}/lock          lock or unlock a room
//   POST /api/class/patch     {"rooms":[...]|"*", "patch":{...}} or {"rooms":..., "reset":true}
//   POST|DELETE /api/class/spotlight {"room":...}  show one room's scene to the class
//   POST|DELETE /api/class/lock [{"rooms":[...]|"*"}]  lock or unlock every room of the class
//   POST /api/class/rooms     {"prefix":"NAME","count":N}  rooms NAME-01 ... with a token each
//   GET|POST /api/class/render {"render":"server"|"browser"|"auto"}  who draws the class
//   GET /api/class/load       the cores busy and each room's fps against its target
// ?class=NAME names the class (rooms NAME-NN) the action is for: "*" then means its rooms, and
// a proxy can route by it. Without it the action is for the whole server.
#pragma once

#include <string_view>

#include "net/http_types.hpp"
#include "net/routes.hpp"
#include "net/server_state.hpp"

namespace litstream::net {

Response handle_room_lock(ServerState& state, const Route& route, const Request& req,
                          std::string_view client);
Response handle_class(ServerState& state, const Route& route, const Request& req,
                      std::string_view client);

}  // namespace litstream::net
