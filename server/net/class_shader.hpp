// POST|DELETE /api/class/shader[?class=NAME] (the teacher, admin token): one shader for every
// room of the class. POST {"lighting":…,"deform":…[,"rooms":…]} checks and probes the source
// once (it is the same text for every room), then gives it to each room, all or nothing: a
// refused source is the 400 of PUT /api/rooms/{room}/shader and no room changes. DELETE (or
// both files null) puts the rooms back on the lecture's shader. Answers as POST /api/class/patch.
#pragma once

#include <string_view>

#include "net/api.hpp"
#include "net/routes.hpp"
#include "net/server_state.hpp"

namespace litstream::net {

void handle_class_shader(ServerState& state, const Route& route, Request&& req, Send send,
                         std::string_view client);

}  // namespace litstream::net
