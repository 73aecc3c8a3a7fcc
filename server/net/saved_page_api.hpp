// GET /api/rooms/{room}/page.html (and /api/page.html): the room's saved page
// (net/saved_page.hpp) as an attachment. Read like frame.png: no token, the room as
// room_for() finds it; ?t= freezes the page at that animation time.
#pragma once

#include <optional>

#include "net/http_types.hpp"
#include "net/server_state.hpp"

namespace litstream::net {

Response handle_saved_page(ServerState& state, stream::Room& room, const Request& req,
                           std::optional<double> frozen_time);

}  // namespace litstream::net
