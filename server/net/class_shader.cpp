#include "net/class_shader.hpp"

#include <memory>
#include <nlohmann/json.hpp>

#include "log.hpp"
#include "net/class_actions.hpp"
#include "net/request_auth.hpp"
#include "net/responses.hpp"
#include "net/room_listing.hpp"
#include "net/shader_api.hpp"
#include "protocol/client_messages.hpp"
#include "stream/room_name.hpp"

namespace litstream::net {

namespace {

using nlohmann::json;

constexpr std::string_view kClassShaderShape =
    "{\"lighting\": \"...\" or null, \"deform\": \"...\" or null, \"rooms\": \"*\" or [names]} "
    "(a file left out or null: the lecture's; rooms: every room of the class when left out)";

// "rooms" of the body, "*" when it names none.
json with_rooms(json doc) {
  if (!doc.contains("rooms")) doc["rooms"] = "*";
  return doc;
}

// The files of the body ("rooms" aside): what every room is to draw. A file the body leaves out
// is the lecture's, so that every room ends up with the same, once-checked shader.
shader::SceneShader pushed_shader(const json& doc, protocol::ShaderRequest& request) {
  json files = doc;
  files.erase("rooms");
  auto parsed = protocol::parse_shader_request(files, false);
  if (const auto* e = std::get_if<protocol::MessageError>(&parsed))
    throw BadRequest{http::status::bad_request, e->message, e->path};
  request = std::get<protocol::ShaderRequest>(parsed);
  shader::SceneShader next;
  if (request.lighting) next.lighting = *request.lighting;
  if (request.deform) next.deform = *request.deform;
  return next;
}

// Every room of the body back on the lecture's files (a room that has none of its own is left
// as it is).
Response reset_rooms(ServerState& state, const Request& req, const json& doc,
                     const std::string& klass) {
  return each_room(state, req, doc, klass, "the lecture's shader", [](stream::Room& room) {
    const bool own = room.shader()->sources.own();
    const auto now = own ? room.set_shader({}) : room.shader();
    return json{{"version", now->version}, {"changed", own}};
  });
}

// Checks `next` once (on the shader worker, the probe child, the first render thread), then
// gives it to every room of the body; or answers the refusal, with no room changed.
void push_to_rooms(ServerState& state, std::shared_ptr<const Request> req, json doc,
                   std::string klass, const std::vector<std::string>& names,
                   shader::SceneShader next, const protocol::ShaderRequest& request, Send send) {
  if (const auto why = shaders_unavailable(state))
    return send(json_error(reply_to(*req), http::status::service_unavailable, *why));
  auto trial_room = names.empty() ? nullptr : state.find_room(names.front());
  if (!trial_room) trial_room = state.find_room(stream::kDefaultRoom);
  auto reply = [send, to = reply_to(*req)](http::status status, const json& body) {
    Response res = json_response(to, status, body);
    if (status == http::status::service_unavailable) res.set(http::field::retry_after, "1");
    send(std::move(res));
  };
  auto passed = [&state, req, doc, klass, next, send] {
    try {
      send(each_room(state, *req, doc, klass, "a pushed shader", [&next](stream::Room& room) {
        return json{{"version", room.set_shader(next)->version}};
      }));
    } catch (const BadRequest& e) {  // checked before: the rooms' names do not change
      send(json_error(reply_to(*req), e.status, e.message, e.path));
    }
  };
  const std::string who = klass.empty() ? "the whole server's push" : "class " + klass + "'s push";
  try_shader_set(state, who, std::move(trial_room), next, shader_set(state, next, request), reply,
                 passed);
}

}  // namespace

void handle_class_shader(ServerState& state, const Route& route, Request&& req, Send send,
                         std::string_view client) {
  const bool post = req.method() == http::verb::post;
  if (!post && req.method() != http::verb::delete_)
    return send(method_not_allowed(req, "POST, DELETE"));
  if (auto refused = check_teacher(state, req, client, "a class's shader"))
    return send(std::move(*refused));
  try {
    const auto query = class_query(route);
    if (!query) throw BadRequest{http::status::bad_request, class_rule(), ""};
    if (!post) {
      const json doc = req.body().empty()
                           ? json{{"rooms", "*"}}
                           : object_body(req, {"rooms"}, "{\"rooms\": \"*\" or [names]}, or none");
      target_rooms(state, doc, *query);  // a bad "rooms" is refused before any room changes
      return send(reset_rooms(state, req, doc, *query));
    }
    const json doc =
        with_rooms(object_body(req, {"lighting", "deform", "rooms"}, kClassShaderShape));
    const auto names = target_rooms(state, doc, *query);
    protocol::ShaderRequest request;
    const auto next = pushed_shader(doc, request);
    if (!next.own()) return send(reset_rooms(state, req, doc, *query));
    push_to_rooms(state, std::make_shared<const Request>(std::move(req)), doc, *query, names, next,
                  request, std::move(send));
  } catch (const BadRequest& e) {
    send(json_error(reply_to(req), e.status, e.message, e.path));
  }
}

}  // namespace litstream::net
