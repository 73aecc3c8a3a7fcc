#include "net/viewer_list.hpp"

#include <algorithm>
#include <cmath>

#include "net/request_auth.hpp"
#include "net/responses.hpp"
#include "protocol/messages.hpp"
#include "stream/room.hpp"

namespace litstream::net {

using nlohmann::json;

namespace {

json rtt_ms(const std::optional<double>& seconds) {
  return seconds ? json(std::round(*seconds * 1e4) / 10.0) : json(nullptr);
}

const char* render_name(stream::ViewMode mode) {
  return mode == stream::ViewMode::Server ? "server" : "browser";
}

const char* format_name(stream::ViewMode mode) {
  switch (mode) {
    case stream::ViewMode::Server: return "jpeg";
    case stream::ViewMode::Browser: return "binary";
    case stream::ViewMode::BrowserJson: return "json";
  }
  return "jpeg";
}

}  // namespace

json viewer_json(const stream::ViewerReport& v, double room_fps) {
  return {{"client", v.client},
          {"kind", v.kind == stream::ViewerKind::WebSocket ? "websocket" : "mjpeg"},
          {"render", render_name(v.mode)},
          {"format", format_name(v.mode)},
          {"tier", v.tier.empty() ? json(nullptr) : json(v.tier)},
          {"fps", protocol::tenths(v.fps)},
          {"bytes_per_second", std::llround(v.bytes_per_second)},
          {"frames_sent", v.frames_sent},
          {"dropped", v.dropped},
          {"rtt_ms", rtt_ms(v.rtt_seconds)},
          {"behind", stream::is_behind(v, room_fps)},
          {"connected_seconds", std::round(v.connected_seconds)}};
}

json link_json(const std::optional<stream::LinkSummary>& s) {
  if (!s) return nullptr;
  return {{"viewers", s->viewers},
          {"behind", s->behind},
          {"fps", protocol::tenths(s->fps)},
          {"rtt_ms", rtt_ms(s->rtt_seconds)}};
}

void add_links(json& listing, const std::vector<std::shared_ptr<stream::Room>>& rooms) {
  for (auto& entry : listing["rooms"]) {
    const auto it = std::find_if(rooms.begin(), rooms.end(), [&](const auto& r) {
      return r->name() == entry.value("name", "");
    });
    if (it == rooms.end()) continue;
    entry["link"] = link_json(stream::summarize_links((*it)->viewer_reports(), (*it)->fps()));
  }
}

Response handle_room_viewers(ServerState& state, const Route& route, const Request& req,
                             std::string_view client) {
  if (req.method() != http::verb::get) return method_not_allowed(req, "GET");
  if (auto refused = check_teacher(state, req, client, "listing a room's viewers"))
    return std::move(*refused);
  const auto room = state.find_room(route.room);
  if (!room)
    return json_error(reply_to(req), http::status::not_found, "no room '" + route.room + "'");
  const double room_fps = room->fps();
  const auto reports = room->viewer_reports();
  json list = json::array();
  for (const auto& v : reports) list.push_back(viewer_json(v, room_fps));
  return json_response(reply_to(req), http::status::ok,
                       json{{"room", route.room},
                            {"fps", protocol::tenths(room_fps)},
                            {"viewers", list},
                            {"link", link_json(stream::summarize_links(reports, room_fps))}});
}

}  // namespace litstream::net
