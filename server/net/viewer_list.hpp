// Each viewer's link, for the teacher (docs/classroom.md): GET /api/rooms/{room}/viewers, admin
// mode and the admin token only, lists a room's viewers as their sessions measure them; and
// the room's worst link as the teacher's tile shows it ("link" in the grid's "rooms" message).
#pragma once

#include <memory>
#include <nlohmann/json.hpp>
#include <string_view>
#include <vector>

#include "net/http_types.hpp"
#include "net/routes.hpp"
#include "net/server_state.hpp"
#include "stream/link_summary.hpp"

namespace litstream::net {

Response handle_room_viewers(ServerState& state, const Route& route, const Request& req,
                             std::string_view client);

nlohmann::json viewer_json(const stream::ViewerReport& viewer, double room_fps);
// {"viewers", "behind", "fps", "rtt_ms"} of the worst viewer; null when the room has none.
nlohmann::json link_json(const std::optional<stream::LinkSummary>& summary);
// Adds "link" (link_json) to each room of a listing (room_listing.hpp) that is in `rooms`.
void add_links(nlohmann::json& listing, const std::vector<std::shared_ptr<stream::Room>>& rooms);

}  // namespace litstream::net
