#include "net/room_listing.hpp"

#include <chrono>
#include <cmath>
#include <ctime>

#include "stream/room_name.hpp"

namespace litstream::net {

using nlohmann::json;

namespace {

double seconds_ago(std::chrono::duration<double> d) { return std::round(d.count() * 10.0) / 10.0; }

std::string utc_text(std::chrono::system_clock::time_point at) {
  const std::time_t t = std::chrono::system_clock::to_time_t(at);
  std::tm tm{};
  gmtime_r(&t, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return buf;
}

// What the teacher's tile says of the room's shader: whose each file is, its version, the
// watchdog's fallback and the last refused try (null: none since the last success).
json shader_summary(const stream::Room& r) {
  const auto shader = r.shader();
  const auto origin = [](const std::optional<std::string>& own) {
    return own ? "room" : "lecture";
  };
  const auto refusal = r.shader_refusal();
  return {{"lighting", origin(shader->sources.lighting)},
          {"deform", origin(shader->sources.deform)},
          {"version", shader->version},
          {"fallback", shader->fallback.empty() ? json(nullptr) : json(shader->fallback)},
          {"refused", refusal ? json{{"at", utc_text(refusal->at)},
                                     {"seconds_ago",
                                      seconds_ago(std::chrono::system_clock::now() - refusal->at)},
                                     {"error", refusal->error}}
                              : json(nullptr)}};
}

}  // namespace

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
          {"fps_cap", cap > 0.0 ? json(std::round(cap * 10.0) / 10.0) : json(nullptr)},
          {"shader", shader_summary(r)}};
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
