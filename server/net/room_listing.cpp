#include "net/room_listing.hpp"

#include <chrono>
#include <cmath>

#include "stream/room_name.hpp"

namespace litstream::net {

using nlohmann::json;

json room_json(const stream::Room& r) {
  const double cap = r.fps_cap();
  const stream::ClassState held = r.class_state();
  const auto changed = r.last_change();
  const json changed_ago =
      changed
          ? json(std::round(
                     std::chrono::duration<double>(stream::Room::Clock::now() - *changed).count() *
                     10.0) /
                 10.0)
          : json(nullptr);
  return {{"name", r.name()},
          {"viewers", r.viewers()},
          {"fps", std::round(r.fps() * 10.0) / 10.0},
          {"version", r.state()->version},
          {"changed_seconds_ago", changed_ago},
          {"protected", r.is_protected()},
          {"locked", held.locked},
          {"spotlight", held.spotlight.empty() ? json(nullptr) : json(held.spotlight)},
          {"fps_cap", cap > 0.0 ? json(std::round(cap * 10.0) / 10.0) : json(nullptr)}};
}

json room_listing(ServerState& state, const std::string& klass) {
  std::vector<std::shared_ptr<stream::Room>> rooms;
  state.list_rooms(rooms);
  json list = json::array();
  for (const auto& r : rooms)
    if (klass.empty() || stream::class_of(r->name()) == klass) list.push_back(room_json(*r));
  const auto spot = state.spotlight_of(klass);
  return {{"rooms", list},
          {"max_rooms", state.max_rooms()},
          {"admin_mode", state.admin_mode()},
          {"frame_budget", state.frame_budget()},
          {"spotlight", spot ? json(*spot) : json(nullptr)}};
}

std::optional<std::string> class_query(const Route& route) {
  const auto q = query_value(route.query, "class");
  if (!q) return std::string();
  std::string name;
  if (!percent_decode(*q, name) || !stream::valid_class_name(name)) return std::nullopt;
  return name;
}

std::string class_rule() {
  return "?class= is " + std::string(stream::kRoomNameRule) + ", at most " +
         std::to_string(stream::kMaxClassName) + " characters";
}

}  // namespace litstream::net
