#include "net/api.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>

#include "log.hpp"
#include "net/class_api.hpp"
#include "net/class_shader.hpp"
#include "net/etag.hpp"
#include "net/request_auth.hpp"
#include "net/responses.hpp"
#include "net/room_listing.hpp"
#include "net/saved_page_api.hpp"
#include "net/shader_api.hpp"
#include "net/static_files.hpp"
#include "net/viewer_list.hpp"
#include "params/param_json.hpp"
#include "stream/scene_export.hpp"

namespace litstream::net {

namespace {

using nlohmann::json;

// The response makers of responses.hpp, for this request.
Response error(const Request& req, http::status status, std::string_view message,
               std::string_view path = "") {
  return json_error(reply_to(req), status, message, path);
}

Response json_ok(const Request& req, const json& body, http::status status = http::status::ok) {
  return json_response(reply_to(req), status, body);
}

Response params_response(const Request& req, const stream::ParamsState& s) {
  Response res = body_response(reply_to(req), http::status::ok, "application/json", s.json);
  res.set("X-Litstream-Version", std::to_string(s.version));
  return res;
}

Response handle_params(ServerState& state, stream::Room& room, const Request& req,
                       std::string_view client) {
  const auto method = req.method();
  if (method == http::verb::get) return params_response(req, *room.state());
  if (method != http::verb::patch && method != http::verb::put)
    return method_not_allowed(req, "GET, PATCH, PUT");
  if (auto refused = check_write(state, room, req, client)) return std::move(*refused);
  const std::string type = media_type(req);
  const bool patch = method == http::verb::patch;
  const bool type_ok =
      type == "application/json" || (patch && type == "application/merge-patch+json");
  if (!type_ok) {
    return error(req, http::status::unsupported_media_type,
                 std::string(patch ? "PATCH needs Content-Type application/merge-patch+json or "
                                     "application/json"
                                   : "PUT needs Content-Type application/json") +
                     (type.empty() ? ", got none" : ", got '" + type + "'"));
  }
  try {
    const json doc = params::parse_json_text(req.body());
    const auto next = room.update([&](const params::Params& current) {
      return patch ? params::apply_merge_patch(state.table(), current, doc)
                   : params::from_json(state.table(), doc, params::Params{});
    });
    log::debug("api", "room " + room.name() + ": params version " + std::to_string(next->version));
    return params_response(req, *next);
  } catch (const params::ParamError& e) {
    return error(req, http::status::bad_request, e.what(), e.path());
  } catch (const std::exception& e) {
    return error(req, http::status::bad_request, e.what());
  }
}

Response handle_healthz(ServerState& state, const Request& req) {
  const auto info = state.renderer_info();
  const auto renderer = state.renderer_health();  // unhealthy: failing long enough to be restarted
  const double uptime = state.uptime_s();
  json body = {{"status", state.stopping()     ? "stopping"
                          : renderer.unhealthy ? "renderer_failing"
                                               : "ok"},
               {"gl_renderer", info.gl_renderer},
               {"gl_version", info.gl_version},
               {"egl_path", info.egl_path},
               {"uptime_seconds", std::round(uptime * 1000.0) / 1000.0},
               {"rooms", state.metrics().rooms.load()},
               {"viewers",
                state.metrics().viewers_ws.load() + state.metrics().viewers_mjpeg.load()},
               {"renderer",
                {{"state", stream::state_name(renderer.state)},
                 {"failing_seconds", std::round(renderer.failing_seconds * 10.0) / 10.0},
                 {"last_error", renderer.last_error},
                 {"rebuild_attempts", renderer.rebuild_attempts},
                 {"detects_resets", info.detects_resets},
                 {"render_threads", info.render_threads},
                 {"rooms_failing", state.metrics().rooms_render_failing.load()}}}};
  return json_ok(req, body,
                 state.stopping() || renderer.unhealthy ? http::status::service_unavailable
                                                        : http::status::ok);
}

// POST /api/rooms {"name": ..., "token": ...?}
Response create_room(ServerState& state, const Request& req, std::string_view client) {
  if (auto refused = check_admin(state, req, client, "creating a room")) return std::move(*refused);
  if (media_type(req) != "application/json")
    return error(req, http::status::unsupported_media_type,
                 "POST /api/rooms needs Content-Type application/json");
  json doc;
  try {
    doc = params::parse_json_text(req.body());
  } catch (const std::exception& e) {
    return error(req, http::status::bad_request, e.what());
  }
  if (!doc.is_object())
    return error(req, http::status::bad_request,
                 "the body is a JSON object {\"name\": ..., \"token\": ...}");
  for (const auto& [key, value] : doc.items())
    if (key != "name" && key != "token")
      return error(req, http::status::bad_request,
                   "unknown field '" + key + "'; a room has \"name\" and an optional \"token\"",
                   "/" + key);
  const auto name = doc.find("name");
  if (name == doc.end() || !name->is_string() ||
      !stream::valid_room_name(name->get_ref<const std::string&>()))
    return error(req, http::status::bad_request,
                 "\"name\" is " + std::string(stream::kRoomNameRule), "/name");
  std::optional<stream::TokenHash> token;
  if (const auto t = doc.find("token"); t != doc.end()) {
    if (!t->is_string() || t->get_ref<const std::string&>().empty() ||
        t->get_ref<const std::string&>().size() > 256)
      return error(req, http::status::bad_request, "\"token\" is a string of 1 to 256 characters",
                   "/token");
    token = stream::hash_token(t->get_ref<const std::string&>());
  }
  const std::string room_name = name->get<std::string>();
  const auto made = state.create_room(room_name, std::move(token));
  using S = stream::RoomRegistry::Status;
  if (made.status == S::Exists)
    return error(req, http::status::conflict, "room '" + room_name + "' exists already", "/name");
  if (made.status == S::Full)
    return error(req, http::status::too_many_requests,
                 "no space for room '" + room_name + "': the server holds at most " +
                     std::to_string(state.max_rooms()) + " rooms");
  if (!made.room) return error(req, http::status::bad_request, "bad room name", "/name");
  log::info("api", "room " + room_name + " created" +
                       (made.room->is_protected() ? " (protected by a token)" : ""));
  Response res = json_ok(req, room_json(*made.room), http::status::created);
  res.set(http::field::location, "/api/rooms/" + room_name);
  return res;
}

Response handle_rooms(ServerState& state, const Route& route, const Request& req,
                      std::string_view client) {
  if (req.method() == http::verb::post) return create_room(state, req, client);
  if (req.method() != http::verb::get) return method_not_allowed(req, "GET, POST");
  const auto klass = class_query(route);
  if (!klass) return error(req, http::status::bad_request, class_rule());
  return json_ok(req, room_listing(state, *klass));
}

// GET or DELETE /api/rooms/{room}
Response handle_room_item(ServerState& state, const Route& route, const Request& req,
                          std::string_view client) {
  if (req.method() != http::verb::get && req.method() != http::verb::delete_)
    return method_not_allowed(req, "GET, DELETE");
  const auto room = state.find_room(route.room);
  if (req.method() == http::verb::get) {
    if (!room) return error(req, http::status::not_found, "no room '" + route.room + "'");
    return json_ok(req, room_json(*room));
  }
  if (state.admin_mode()) {
    if (auto refused = check_admin(state, req, client, "deleting a room"))
      return std::move(*refused);
  } else if (room) {
    if (auto refused = check_write(state, *room, req, client)) return std::move(*refused);
  }
  if (route.room == stream::kDefaultRoom)
    return error(req, http::status::conflict,
                 "the room '" + std::string(stream::kDefaultRoom) +
                     "' always exists and cannot be deleted");
  switch (state.delete_room(route.room)) {
    case stream::RoomRegistry::Status::Ok: break;
    case stream::RoomRegistry::Status::NotFound:
      return error(req, http::status::not_found, "no room '" + route.room + "'");
    default: return error(req, http::status::bad_request, "bad room name");
  }
  log::info("api", "room " + route.room + " deleted");
  return empty_response(reply_to(req), http::status::no_content);
}

// A file under `root` (the page, or the shaders at /shaders/...), for GET and HEAD.
Response handle_file(const std::filesystem::path& root, std::string_view path, const Route& route,
                     const Request& req) {
  if (req.method() != http::verb::get && req.method() != http::verb::head)
    return method_not_allowed(req, "GET, HEAD");
  const StaticFile f = resolve_static(root, path);
  if (f.status == StaticStatus::BadRequest)
    return error(req, http::status::bad_request, "the path is not allowed: " + route.path);
  if (f.status != StaticStatus::Ok)
    return error(req, http::status::not_found, "no such file: " + route.path);
  auto data = read_file(f.file);
  if (!data) return error(req, http::status::not_found, "cannot read: " + route.path);
  const bool head = req.method() == http::verb::head;
  const std::size_t size = data->size();
  Response res = body_response(reply_to(req), http::status::ok, mime_type(f.file),
                               head ? std::string() : std::move(*data), "no-cache");
  if (head) res.content_length(size);  // what GET would send, without the body
  return res;
}

// "t" as seconds: a finite number.
bool parse_time(const std::string& text, double& t) {
  const char* first = text.data();
  const char* last = first + text.size();
  const auto [ptr, ec] = std::from_chars(first, last, t);
  return ec == std::errc() && ptr == last && std::isfinite(t) && std::abs(t) <= 1e9;
}

// ?t= of a request: false (and a 400 in `err`) when it is there but not a finite number.
bool time_query(const Route& route, const Request& req, std::optional<double>& t,
                std::optional<Response>& err) {
  const auto v = query_value(route.query, "t");
  if (!v) return true;
  std::string decoded;
  double value = 0.0;
  if (!percent_decode(*v, decoded) || !parse_time(decoded, value)) {
    err = error(req, http::status::bad_request,
                "t must be a finite number of seconds, got '" + *v + "'");
    return false;
  }
  t = value;
  return true;
}

void set_frame_headers(Response& res, std::uint64_t version, double time) {
  res.set("X-Litstream-Version", std::to_string(version));
  char text[32];
  std::snprintf(text, sizeof text, "%.6f", time);
  res.set("X-Litstream-Time", text);
}

// `bytes` with a strong ETag, revalidated on every use (Cache-Control: no-cache); a matching
// If-None-Match gets 304 without the body.
Response cacheable_response(const Request& req, std::string_view media_type,
                            const std::vector<std::uint8_t>& bytes) {
  const std::string etag = strong_etag(bytes);
  const auto match = req.find(http::field::if_none_match);
  const bool unchanged =
      match != req.end() &&
      none_match_hits(std::string_view(match->value().data(), match->value().size()), etag);
  Response res = unchanged ? empty_response(reply_to(req), http::status::not_modified)
                           : body_response(reply_to(req), http::status::ok, media_type,
                                           std::string(bytes.begin(), bytes.end()), "no-cache");
  res.set(http::field::etag, etag);
  res.set(http::field::cache_control, "no-cache");
  return res;
}

// GET /textures/{name}: the texels the renderer samples, for the browser renderer.
Response handle_texture(ServerState& state, const Route& route, const Request& req) {
  if (req.method() != http::verb::get) return method_not_allowed(req, "GET");
  std::string name;
  if (!percent_decode(std::string_view(route.path).substr(std::string_view("/textures/").size()),
                      name))
    return error(req, http::status::bad_request, "bad percent-encoding in the texture name");
  const params::ParamDef* def = state.table().find("texture");
  const auto& known = def->choices;
  if (std::find(known.begin(), known.end(), name) == known.end()) {
    std::string list;
    for (const auto& k : known) list += (list.empty() ? "" : ", ") + k;
    return error(req, http::status::not_found, "no texture '" + name + "'; known: " + list);
  }
  try {
    const stream::TextureFile file = stream::texture_file(state.config().texture_dir, name);
    return cacheable_response(req, file.media_type, file.bytes);
  } catch (const std::exception& e) {
    return error(req, http::status::service_unavailable,
                 std::string("texture '") + name + "' cannot be read: " + e.what());
  }
}

// scene.glb of `room` at ?t= (now by default), built on this thread: no GL, no render queue.
// Strong ETag of the bytes; a matching If-None-Match gets 304.
Response handle_scene_glb(ServerState& state, stream::Room& room, const Route& route,
                          const Request& req) {
  if (req.method() != http::verb::get) return method_not_allowed(req, "GET");
  std::optional<double> t;
  std::optional<Response> err;
  if (!time_query(route, req, t, err)) return std::move(*err);
  const stream::RenderJob job = room.snapshot_job(t);
  std::vector<std::uint8_t> glb;
  try {
    glb = stream::scene_glb(job.state->params, job.time, state.config().texture_dir);
  } catch (const std::exception& e) {
    return error(req, http::status::service_unavailable,
                 std::string("scene export failed: ") + e.what());
  }
  Response res = cacheable_response(req, "model/gltf-binary", glb);
  set_frame_headers(res, job.state->version, job.time);
  return res;
}

// frame.jpg or frame.png (lossless) of `room`, now or at ?t=.
void handle_frame(ServerState& state, std::shared_ptr<stream::Room> room, const Route& route,
                  const Request& req, Send send) {
  const auto encoding = route.resource == Resource::FramePng ? stream::ImageEncoding::Png
                                                             : stream::ImageEncoding::Jpeg;
  if (req.method() != http::verb::get) return send(method_not_allowed(req, "GET"));
  std::optional<double> t;
  std::optional<Response> err;
  if (!time_query(route, req, t, err)) return send(std::move(*err));
  // The frame comes later, on an encoder thread: the answer is made then, and sent.
  auto done = [send, to = reply_to(req)](stream::FramePtr frame, const std::string& why) {
    if (!frame) return send(json_error(to, http::status::service_unavailable, why));
    Response res = body_response(
        to, http::status::ok,
        frame->encoding == stream::ImageEncoding::Png ? "image/png" : "image/jpeg",
        std::string(reinterpret_cast<const char*>(frame->image.data()), frame->image.size()));
    set_frame_headers(res, frame->version, frame->time);
    send(std::move(res));
  };
  if (!state.snapshot(std::move(room), t, std::move(done), encoding)) {
    state.metrics().refuse(stream::Refusal::Busy);
    Response res = error(req, http::status::service_unavailable,
                         "too many frames requested at once; retry shortly");
    res.set(http::field::retry_after, "1");
    send(std::move(res));
  }
}

}  // namespace

std::shared_ptr<stream::Room> room_for(ServerState& state, const Route& route, const Request& req,
                                       std::optional<Response>& err) {
  if (route.resource == Resource::BadRoom) {
    err = error(req, http::status::bad_request,
                "room names are " + std::string(stream::kRoomNameRule));
    return nullptr;
  }
  const auto found = state.find_or_create_room(route.room);
  if (found.status == stream::RoomRegistry::Status::NotFound) {
    err = error(req, http::status::not_found,
                "no room '" + route.room + "' (rooms are created with POST /api/rooms)");
    return nullptr;
  }
  if (found.status == stream::RoomRegistry::Status::Full) {
    err = error(req, http::status::too_many_requests,
                "no room '" + route.room + "' and no space for another: the server holds at most " +
                    std::to_string(state.max_rooms()) + " rooms");
    return nullptr;
  }
  if (!found.room) {
    err = error(req, http::status::bad_request, "bad room name");
    return nullptr;
  }
  return found.room;
}

void handle_request(ServerState& state, const Route& route, Request&& req, Send send,
                    std::string_view client) {
  switch (route.resource) {
    case Resource::Healthz:
      if (req.method() != http::verb::get) return send(method_not_allowed(req, "GET"));
      return send(handle_healthz(state, req));
    case Resource::Metrics: {
      if (req.method() != http::verb::get) return send(method_not_allowed(req, "GET"));
      return send(body_response(reply_to(req), http::status::ok,
                                "text/plain; version=0.0.4; charset=utf-8",
                                state.metrics().prometheus()));
    }
    case Resource::RoomList: return send(handle_rooms(state, route, req, client));
    case Resource::RoomItem: return send(handle_room_item(state, route, req, client));
    case Resource::RoomLock: return send(handle_room_lock(state, route, req, client));
    case Resource::RoomViewers: return send(handle_room_viewers(state, route, req, client));
    case Resource::Class: return send(handle_class(state, route, req, client));
    case Resource::ClassShader:
      return handle_class_shader(state, route, std::move(req), std::move(send), client);
    case Resource::Static:
      return send(handle_file(state.config().web_root, route.path, route, req));
    case Resource::Shader:
      return send(handle_file(
          state.config().shader_dir,
          std::string_view(route.path).substr(std::string_view("/shaders").size()), route, req));
    case Resource::Texture: return send(handle_texture(state, route, req));
    case Resource::NotFound:
      return send(error(req, http::status::not_found, "no such resource: " + route.path));
    case Resource::WebSocket:
    case Resource::ClassStream:
      if (req.method() != http::verb::get) return send(method_not_allowed(req, "GET"));
      return send(error(req, http::status::upgrade_required,
                        "this is a WebSocket endpoint: send an Upgrade: websocket request"));
    case Resource::Mjpeg:  // served by MjpegSession; a wrong method ends up here
      return send(method_not_allowed(req, "GET"));
    case Resource::Schema:
    case Resource::Params:
    case Resource::Frame:
    case Resource::FramePng:
    case Resource::SceneGlb:
    case Resource::RoomShader:
    case Resource::SavedPage:
    case Resource::BadRoom: break;
  }
  std::optional<Response> err;
  auto room = room_for(state, route, req, err);
  if (!room) return send(std::move(*err));
  if (route.resource == Resource::Schema) {
    if (req.method() != http::verb::get) return send(method_not_allowed(req, "GET"));
    return send(body_response(reply_to(req), http::status::ok, "application/json",
                              state.schema_text(), "no-cache"));
  }
  if (route.resource == Resource::Params) return send(handle_params(state, *room, req, client));
  if (route.resource == Resource::SceneGlb) return send(handle_scene_glb(state, *room, route, req));
  if (route.resource == Resource::RoomShader)
    return handle_shader(state, std::move(room), req, std::move(send), client);
  if (route.resource == Resource::SavedPage) {
    if (req.method() != http::verb::get) return send(method_not_allowed(req, "GET"));
    std::optional<double> t;
    if (!time_query(route, req, t, err)) return send(std::move(*err));
    return send(handle_saved_page(state, *room, req, t));
  }
  handle_frame(state, std::move(room), route, req, std::move(send));
}

}  // namespace litstream::net
