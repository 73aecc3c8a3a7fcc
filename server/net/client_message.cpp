#include "net/client_message.hpp"

#include <array>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>

#include "params/param_json.hpp"
#include "protocol/message_types.hpp"
#include "stream/room.hpp"

namespace litstream::net {

namespace {

using nlohmann::json;

struct MessageContext {
  const params::ParamTable& table;
  stream::Room& room;
  ClientAuth* auth;
  ClientView* view;
  ClientShader* shader;
};

// The request a protocol parse function read, or its error thrown as the handlers' errors are.
template <typename Request>
Request parsed_or_throw(protocol::Parsed<Request> parsed) {
  if (const auto* e = std::get_if<protocol::MessageError>(&parsed))
    throw params::ParamError(e->path, e->message);
  return std::get<Request>(std::move(parsed));
}

// {"type":"auth","token":"..."}: asks for write permission; the reply says whether it was given.
void handle_auth(const json& msg, MessageContext& c) {
  const auto request = parsed_or_throw(protocol::parse_auth_request(msg));
  if (!c.auth) throw params::ParamError("/type", "auth is not available on this connection");
  const ClientAuth::Verdict v =
      c.auth->check ? c.auth->check(request.token) : ClientAuth::Verdict{};
  c.auth->may_write = v.ok;
  c.auth->admin = v.ok && v.admin;
  c.auth->retry_after = v.retry_after;
  protocol::AuthReply reply;
  reply.ok = v.ok;
  if (v.retry_after) reply.retry_after_ms = v.retry_after->count();
  c.auth->reply = protocol::wire_text(reply);
}

// A locked or protected room says so before anything is read of a message that changes it;
// `what`: "parameters" or "shader".
void check_may_change(const MessageContext& c, const std::string& what) {
  if (c.room.locked() && !(c.auth && c.auth->admin))
    throw params::ParamError("", "room '" + c.room.name() + "' is locked by the teacher: its " +
                                     what + " cannot be changed now (watching goes on)");
  if (c.room.is_protected() && !(c.auth && c.auth->may_write))
    throw params::ParamError(
        "", "room '" + c.room.name() +
                "' is protected: send {\"type\":\"auth\",\"token\":\"...\"} with its "
                "token first to change its " +
                what + " (watching needs none)");
}

// {"type":"params","patch":{...}}: a merge patch of the room's parameters, all or nothing.
void handle_params(const json& msg, MessageContext& c) {
  check_may_change(c, "parameters");
  const auto request = parsed_or_throw(protocol::parse_params_request(msg));
  c.room.update([&](const params::Params& current) {
    return params::apply_merge_patch(c.table, current, request.patch);
  });
}

// {"type":"view",...}: JPEG frames, or frame states to draw in the browser.
void handle_view(const json& msg, MessageContext& c) {
  const auto request = parsed_or_throw(protocol::parse_view_request(msg));
  if (!c.view) throw params::ParamError("/type", "view is not available on this connection");
  c.view->requested = request.render == protocol::Renderer::Server ? stream::ViewMode::Server
                      : request.format == protocol::StateFormat::Json
                          ? stream::ViewMode::BrowserJson
                          : stream::ViewMode::Browser;
  c.view->max_kbps = request.max_kbps;
  c.view->pin_full = request.pin_full;
}

// {"type":"shader",...}: the room's own shader, checked and built later by the connection.
void handle_shader(const json& msg, MessageContext& c) {
  if (!c.shader) throw params::ParamError("/type", "shader is not available on this connection");
  check_may_change(c, "shader");
  c.shader->requested = parsed_or_throw(protocol::parse_shader_request(msg));
}

// Every message type a client may send, with its handler: one entry each, in the order of
// protocol::kClientMessageTypes (checked below, so that a new message cannot go unhandled).
struct Handler {
  std::string_view type;
  void (*handle)(const json& msg, MessageContext& c);
};
constexpr std::array kHandlers{Handler{protocol::ParamsRequest::kType, handle_params},
                               Handler{protocol::AuthRequest::kType, handle_auth},
                               Handler{protocol::ViewRequest::kType, handle_view},
                               Handler{protocol::ShaderRequest::kType, handle_shader}};

constexpr bool handles_every_client_message() {
  if (kHandlers.size() != protocol::kClientMessageTypes.size()) return false;
  for (std::size_t i = 0; i < kHandlers.size(); ++i)
    if (kHandlers[i].type != protocol::kClientMessageTypes[i]) return false;
  return true;
}
static_assert(handles_every_client_message(),
              "one handler per message of protocol::kClientMessageTypes, in its order");

std::string known_types() {
  std::string out;
  for (const auto& h : kHandlers) out += (out.empty() ? "\"" : ", \"") + std::string(h.type) + "\"";
  return out;
}

}  // namespace

std::optional<ClientMessageError> handle_client_text(const params::ParamTable& table,
                                                     stream::Room& room, std::string_view text,
                                                     ClientAuth* auth, ClientView* view,
                                                     ClientShader* shader) {
  try {
    const json msg = params::parse_json_text(text);
    if (!msg.is_object())
      throw params::ParamError("", "a message is a JSON object with a \"type\"");
    const auto type = msg.find("type");
    if (type == msg.end() || !type->is_string())
      throw params::ParamError("/type", "a message needs a string \"type\"");
    MessageContext context{table, room, auth, view, shader};
    for (const auto& h : kHandlers) {
      if (type->get_ref<const std::string&>() != h.type) continue;
      h.handle(msg, context);
      return std::nullopt;
    }
    throw params::ParamError("/type", "unknown message type '" + type->get<std::string>() +
                                          "'; known: " + known_types());
  } catch (const params::ParamError& e) {
    return ClientMessageError{e.what(), e.path()};
  } catch (const std::exception& e) {
    return ClientMessageError{e.what(), ""};
  }
}

std::optional<ClientMessageError> parse_teacher_message(std::string_view text, std::string& token) {
  try {
    const json msg = params::parse_json_text(text);
    const auto type = msg.is_object() ? msg.find("type") : msg.end();
    if (type == msg.end() || !type->is_string() || *type != protocol::AuthRequest::kType)
      throw params::ParamError("/type",
                               "the teacher's grid understands only "
                               "{\"type\":\"auth\",\"token\":\"<admin token>\"}");
    token = parsed_or_throw(protocol::parse_auth_request(msg)).token;
    return std::nullopt;
  } catch (const params::ParamError& e) {
    return ClientMessageError{e.what(), e.path()};
  } catch (const std::exception& e) {
    return ClientMessageError{e.what(), ""};
  }
}

}  // namespace litstream::net
