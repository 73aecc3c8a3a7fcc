#include "net/class_api.hpp"

#include <functional>
#include <nlohmann/json.hpp>
#include <set>

#include "log.hpp"
#include "net/class_actions.hpp"
#include "net/request_auth.hpp"
#include "net/responses.hpp"
#include "net/room_listing.hpp"
#include "net/server_load.hpp"
#include "params/param_json.hpp"
#include "stream/room_name.hpp"

namespace litstream::net {

using nlohmann::json;

// The JSON object of a POST body, with only the `allowed` fields.
json object_body(const Request& req, std::initializer_list<std::string_view> allowed,
                 std::string_view shape) {
  if (media_type(req) != "application/json")
    throw BadRequest{http::status::unsupported_media_type,
                     "the body needs Content-Type application/json", ""};
  json doc;
  try {
    doc = params::parse_json_text(req.body());
  } catch (const std::exception& e) {
    throw BadRequest{http::status::bad_request, e.what(), ""};
  }
  if (!doc.is_object())
    throw BadRequest{http::status::bad_request, "the body is a JSON object " + std::string(shape),
                     ""};
  for (const auto& [key, value] : doc.items())
    if (std::find(allowed.begin(), allowed.end(), key) == allowed.end())
      throw BadRequest{http::status::bad_request,
                       "unknown field '" + key + "'; the body is " + std::string(shape), "/" + key};
  return doc;
}

namespace {

bool in_class(std::string_view room, const std::string& klass) {
  return klass.empty() || stream::class_of(room) == klass;
}

// The room `name` of the class; else nullptr, and its 404 result added to `results`.
std::shared_ptr<stream::Room> class_room(ServerState& state, const std::string& name,
                                         const std::string& klass, json& results) {
  auto room = state.find_room(name);
  if (room && in_class(name, klass)) return room;
  results.push_back({{"room", name},
                     {"ok", false},
                     {"status", 404},
                     {"error", room ? "room '" + name + "' is not in class '" + klass + "'"
                                    : "no room '" + name + "'"}});
  return nullptr;
}

}  // namespace

// The rooms of "rooms": "*" (every room of the class, or of the server) or a list of names.
std::vector<std::string> target_rooms(ServerState& state, const json& doc,
                                      const std::string& klass) {
  const auto it = doc.find("rooms");
  std::vector<std::string> names;
  if (it != doc.end() && it->is_string() && *it == "*") {
    std::vector<std::shared_ptr<stream::Room>> all;
    state.list_rooms(all);
    for (const auto& r : all)
      if (in_class(r->name(), klass)) names.push_back(r->name());
    return names;
  }
  if (it == doc.end() || !it->is_array() || it->empty())
    throw BadRequest{http::status::bad_request, "\"rooms\" is \"*\" or a list of room names",
                     "/rooms"};
  std::set<std::string> seen;
  for (std::size_t i = 0; i < it->size(); ++i) {
    const json& name = (*it)[i];
    if (!name.is_string() || !stream::valid_room_name(name.get_ref<const std::string&>()))
      throw BadRequest{http::status::bad_request,
                       "room names are " + std::string(stream::kRoomNameRule),
                       "/rooms/" + std::to_string(i)};
    if (seen.insert(name.get<std::string>()).second) names.push_back(name.get<std::string>());
  }
  return names;
}

// `act` done to each room of doc's "rooms" in the class: the answer has every room's result
// (`act`'s fields, or an error of its own) and how many took it; the log says `what`.
Response each_room(ServerState& state, const Request& req, const json& doc,
                   const std::string& klass, const std::string& what,
                   const std::function<json(stream::Room&)>& act) {
  const auto names = target_rooms(state, doc, klass);
  json results = json::array();
  int applied = 0;
  for (const auto& name : names) {
    const auto room = class_room(state, name, klass, results);
    if (!room) continue;
    try {
      json result{{"room", name}, {"ok", true}};
      result.update(act(*room));
      results.push_back(std::move(result));
      ++applied;
    } catch (const std::exception& e) {
      results.push_back({{"room", name}, {"ok", false}, {"status", 400}, {"error", e.what()}});
    }
  }
  log::info("class", what + " applied to " + std::to_string(applied) + " of " +
                         std::to_string(names.size()) + " rooms" +
                         (klass.empty() ? "" : " of class " + klass));
  return json_response(reply_to(req), http::status::ok,
                       json{{"results", results},
                            {"applied", applied},
                            {"refused", static_cast<int>(names.size()) - applied}});
}

namespace {

// POST /api/class/patch: the same change to each room, atomic and versioned per room.
Response class_patch(ServerState& state, const Request& req, const std::string& klass) {
  constexpr std::string_view kShape =
      "{\"rooms\": \"*\" or [names], \"patch\": {...}} or {\"rooms\": ..., \"reset\": true}";
  const json doc = object_body(req, {"rooms", "patch", "reset"}, kShape);
  const auto patch = doc.find("patch");
  const auto reset = doc.find("reset");
  const bool resetting = reset != doc.end() && *reset == true;
  if ((patch == doc.end()) == !resetting || (reset != doc.end() && !resetting))
    throw BadRequest{http::status::bad_request,
                     "give either \"patch\" (a JSON merge patch) or \"reset\": true", ""};
  if (!resetting) {  // a patch that no room could take is refused before any room is touched
    try {
      params::apply_merge_patch(state.table(), params::Params{}, *patch);
    } catch (const params::ParamError& e) {
      throw BadRequest{http::status::bad_request, e.what(), "/patch" + e.path()};
    }
  }
  return each_room(state, req, doc, klass, resetting ? "reset" : "patch", [&](stream::Room& room) {
    const auto next = room.update([&](const params::Params& current) {
      return resetting ? params::from_json(state.table(), json::object(), params::Params{})
                       : params::apply_merge_patch(state.table(), current, *patch);
    });
    return json{{"version", next->version}};
  });
}

// POST|DELETE /api/class/lock: every room of the class locked (or unlocked) in one request, or
// those of an optional body {"rooms": [...]}.
Response class_lock(ServerState& state, const Request& req, const std::string& klass) {
  const bool lock = req.method() == http::verb::post;
  const json doc =
      req.body().empty()
          ? json{{"rooms", "*"}}
          : object_body(req, {"rooms"}, "{\"rooms\": \"*\" or [names]}, or no body: every room");
  return each_room(state, req, doc, klass, lock ? "lock" : "unlock", [&](stream::Room& room) {
    const bool changed = room.set_locked(lock);
    return json{{"locked", lock}, {"changed", changed}};
  });
}

// POST|DELETE /api/class/spotlight
Response class_spotlight(ServerState& state, const Request& req, const std::string& klass) {
  const json class_field = klass.empty() ? json(nullptr) : json(klass);
  if (req.method() == http::verb::delete_) {
    const bool had = state.spotlight_of(klass).has_value();
    state.spotlight(klass, std::nullopt);
    if (had) log::info("class", "spotlight ended" + (klass.empty() ? "" : " for class " + klass));
    return json_response(reply_to(req), http::status::ok,
                         json{{"class", class_field}, {"spotlight", nullptr}, {"ended", had}});
  }
  const json doc = object_body(req, {"room"}, "{\"room\": name}");
  const auto room = doc.find("room");
  if (room == doc.end() || !room->is_string() ||
      !stream::valid_room_name(room->get_ref<const std::string&>()))
    throw BadRequest{http::status::bad_request,
                     "\"room\" is a room name: " + std::string(stream::kRoomNameRule), "/room"};
  const std::string name = room->get<std::string>();
  if (!state.find_room(name))
    throw BadRequest{http::status::not_found, "no room '" + name + "'", "/room"};
  state.spotlight(klass, name);
  log::info("class", "spotlight on room " + name + (klass.empty() ? "" : " for class " + klass));
  return json_response(reply_to(req), http::status::ok,
                       json{{"class", class_field}, {"spotlight", name}});
}

// POST /api/class/rooms: NAME-01 ... NAME-NN, a fresh token each, shown only in this answer.
Response class_rooms(ServerState& state, const Request& req, const std::string& klass) {
  const json doc = object_body(req, {"prefix", "count"}, "{\"prefix\": name, \"count\": N}");
  const auto prefix = doc.find("prefix");
  if (prefix == doc.end() || !prefix->is_string() ||
      !stream::valid_class_name(prefix->get_ref<const std::string&>()))
    throw BadRequest{http::status::bad_request,
                     "\"prefix\" is " + std::string(stream::kRoomNameRule) + ", at most " +
                         std::to_string(stream::kMaxClassName) + " characters",
                     "/prefix"};
  const std::string name = prefix->get<std::string>();
  if (!klass.empty() && klass != name)
    throw BadRequest{http::status::bad_request,
                     "\"prefix\" must be the class of ?class= ('" + klass + "')", "/prefix"};
  const auto count = doc.find("count");
  if (count == doc.end() || !count->is_number_integer() || *count < 1 || *count > 999)
    throw BadRequest{http::status::bad_request, "\"count\" is a whole number from 1 to 999",
                     "/count"};
  const int n = count->get<int>();
  const int digits = n >= 100 ? 3 : 2;
  if (name.size() + 1 + static_cast<std::size_t>(digits) > 32)
    throw BadRequest{http::status::bad_request,
                     "\"prefix\" is too long for " + std::to_string(n) +
                         " rooms: room names have at most 32 characters",
                     "/prefix"};
  std::vector<stream::RoomRegistry::NewRoom> rooms;
  json sheet = json::array();
  for (int i = 1; i <= n; ++i) {
    std::string number = std::to_string(i);
    number.insert(0, static_cast<std::size_t>(digits) - number.size(), '0');
    const std::string room = name + "-" + number;
    const std::string token = stream::new_token();
    rooms.push_back({room, stream::hash_token(token)});
    sheet.push_back({{"name", room}, {"token", token}, {"url", "/?room=" + room}});
  }
  std::string conflict;
  using S = stream::RoomRegistry::Status;
  switch (state.create_rooms(rooms, &conflict)) {
    case S::Ok: break;
    case S::Exists:
      throw BadRequest{http::status::conflict,
                       "room '" + conflict + "' exists already; no room was created", "/prefix"};
    case S::Full:
      throw BadRequest{
          http::status::conflict,
          "a class of " + std::to_string(n) + " does not fit: the server holds at most " +
              std::to_string(state.max_rooms()) + " rooms (--max-rooms); no room was created",
          "/count"};
    default: throw BadRequest{http::status::bad_request, "bad room name", "/prefix"};
  }
  log::info("class", "class " + name + ": " + std::to_string(n) + " rooms created");
  return json_response(reply_to(req), http::status::created,
                       json{{"class", name}, {"rooms", sheet}});
}

// GET|POST /api/class/render {"render": "server"|"browser"|"auto"}: who draws the class.
Response class_render(ServerState& state, const Request& req, const std::string& klass) {
  const json class_field = klass.empty() ? json(nullptr) : json(klass);
  if (req.method() == http::verb::post) {
    const json doc = object_body(req, {"render"}, R"({"render": "server"|"browser"|"auto"})");
    const auto render = doc.find("render");
    const auto choice = render != doc.end() && render->is_string()
                            ? stream::parse_render_choice(render->get_ref<const std::string&>())
                            : std::nullopt;
    if (!choice)
      throw BadRequest{http::status::bad_request,
                       "\"render\" is \"server\", \"browser\" or \"auto\"", "/render"};
    state.set_render(klass, *choice);
    log::info("class", "drawn by " + std::string(stream::render_choice_name(*choice)) +
                           (klass.empty() ? " for the whole server" : " for class " + klass));
  }
  return json_response(reply_to(req), http::status::ok,
                       json{{"class", class_field},
                            {"render", stream::render_choice_name(state.render_of(klass))}});
}

}  // namespace

Response handle_room_lock(ServerState& state, const Route& route, const Request& req,
                          std::string_view client) {
  const bool lock = req.method() == http::verb::post;
  if (!lock && req.method() != http::verb::delete_) return method_not_allowed(req, "POST, DELETE");
  if (auto refused =
          check_teacher(state, req, client, lock ? "locking a room" : "unlocking a room"))
    return std::move(*refused);
  const auto room = state.find_room(route.room);
  if (!room)
    return json_error(reply_to(req), http::status::not_found, "no room '" + route.room + "'");
  if (room->set_locked(lock))
    log::info("class", "room " + route.room + (lock ? " locked" : " unlocked"));
  return json_response(reply_to(req), http::status::ok,
                       json{{"room", route.room}, {"locked", lock}});
}

Response handle_class(ServerState& state, const Route& route, const Request& req,
                      std::string_view client) {
  const bool load = route.path == "/api/class/load";
  const bool settings = load || route.path == "/api/class/render";  // these answer GET too
  const bool spotlight = route.path == "/api/class/spotlight";
  const bool lock = route.path == "/api/class/lock";
  const bool post = req.method() == http::verb::post;
  const bool deletable = spotlight || lock;  // these answer DELETE too
  if (settings && req.method() != http::verb::get && (load || !post))
    return method_not_allowed(req, load ? "GET" : "GET, POST");
  if (!settings && !post && !(deletable && req.method() == http::verb::delete_))
    return method_not_allowed(req, deletable ? "POST, DELETE" : "POST");
  if (auto refused = check_teacher(state, req, client, "a class action"))
    return std::move(*refused);
  try {
    const auto query = class_query(route);
    if (!query) throw BadRequest{http::status::bad_request, class_rule(), ""};
    const std::string& klass = *query;
    if (load) return json_response(reply_to(req), http::status::ok, server_load(state, klass));
    if (settings) return class_render(state, req, klass);
    if (spotlight) return class_spotlight(state, req, klass);
    if (lock) return class_lock(state, req, klass);
    if (route.path == "/api/class/patch") return class_patch(state, req, klass);
    return class_rooms(state, req, klass);
  } catch (const BadRequest& e) {
    return json_error(reply_to(req), e.status, e.message, e.path);
  }
}

}  // namespace litstream::net
