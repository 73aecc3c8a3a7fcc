// What anyone may know of the rooms, never a token: one room, and the listing of
// GET /api/rooms (the teacher's grid gets the same). And the class a request names (?class=).
#pragma once

#include <nlohmann/json.hpp>
#include <optional>
#include <string>

#include "net/routes.hpp"
#include "net/server_state.hpp"

namespace litstream::net {

nlohmann::json room_json(const stream::Room& room);
// {"rooms":[...], "max_rooms", "admin_mode", "frame_budget", "spotlight"}: the rooms of class
// `klass` ("" : every room) and that class's spotlight (else the server's).
nlohmann::json room_listing(ServerState& state, const std::string& klass);

// ?class= of `route`: "" when absent, nullopt when it is no class name (see class_rule()).
std::optional<std::string> class_query(const Route& route);
std::string class_rule();  // what a class name is, as said to clients
}  // namespace litstream::net
