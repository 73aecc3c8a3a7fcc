#include "net/client_message.hpp"

#include <array>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>

#include "params/param_json.hpp"
#include "protocol/messages.hpp"
#include "stream/room.hpp"

namespace litstream::net {

namespace {

using nlohmann::json;

struct MessageContext {
  const params::ParamTable& table;
  stream::Room& room;
  ClientAuth* auth;
  ClientView* view;
};

// The string member `key` of `msg` if present (nullopt when absent); not a string: an error.
std::optional<std::string> string_member(const json& msg, const char* key) {
  const auto it = msg.find(key);
  if (it == msg.end()) return std::nullopt;
  if (!it->is_string())
    throw params::ParamError(std::string("/") + key,
                             std::string("\"") + key + "\" must be a string");
  return it->get<std::string>();
}

// {"type":"auth","token":"..."}: asks for write permission; the reply says whether it was given.
void handle_auth(const json& msg, MessageContext& c) {
  const auto token = msg.find("token");
  if (token == msg.end() || !token->is_string())
    throw params::ParamError("/token", "an auth message needs a string \"token\"");
  if (!c.auth) throw params::ParamError("/type", "auth is not available on this connection");
  const ClientAuth::Verdict v =
      c.auth->check ? c.auth->check(token->get_ref<const std::string&>()) : ClientAuth::Verdict{};
  c.auth->may_write = v.ok;
  c.auth->admin = v.ok && v.admin;
  c.auth->retry_after = v.retry_after;
  protocol::AuthReply reply;
  reply.ok = v.ok;
  if (v.retry_after) reply.retry_after_ms = v.retry_after->count();
  c.auth->reply = protocol::wire_text(reply);
}

// {"type":"params","patch":{...}}: a merge patch of the room's parameters, all or nothing.
void handle_params(const json& msg, MessageContext& c) {
  if (c.room.locked() && !(c.auth && c.auth->admin))
    throw params::ParamError("", "room '" + c.room.name() +
                                     "' is locked by the teacher: its parameters cannot be "
                                     "changed now (watching goes on)");
  if (c.room.is_protected() && !(c.auth && c.auth->may_write))
    throw params::ParamError(
        "", "room '" + c.room.name() +
                "' is protected: send {\"type\":\"auth\",\"token\":\"...\"} with its "
                "token first to change its parameters (watching needs none)");
  const auto patch = msg.find("patch");
  if (patch == msg.end())
    throw params::ParamError("/patch", "a params message needs a \"patch\" (JSON merge patch)");
  c.room.update([&](const params::Params& current) {
    return params::apply_merge_patch(c.table, current, *patch);
  });
}

// {"type":"view","render":"browser"|"server"[,"format":"binary"|"json"]}: JPEG frames, or
// frame states to draw in the browser.
void handle_view(const json& msg, MessageContext& c) {
  const auto render = string_member(msg, "render");
  if (!render || (*render != "browser" && *render != "server"))
    throw params::ParamError("/render",
                             "a view message needs \"render\": \"browser\" or \"server\"");
  const auto format = string_member(msg, "format");
  if (format && *render == "server")
    throw params::ParamError("/format", "\"format\" is for \"render\": \"browser\" only");
  if (format && *format != "binary" && *format != "json")
    throw params::ParamError("/format", "\"format\" is \"binary\" (the default) or \"json\"");
  if (!c.view) throw params::ParamError("/type", "view is not available on this connection");
  c.view->requested = *render == "server" ? stream::ViewMode::Server
                      : format == "json"  ? stream::ViewMode::BrowserJson
                                          : stream::ViewMode::Browser;
}

// Every message type a client may send, with its handler: one entry each.
struct Handler {
  std::string_view type;
  void (*handle)(const json& msg, MessageContext& c);
};
constexpr std::array kHandlers{Handler{protocol::kParamsRequest, handle_params},
                               Handler{protocol::kAuthRequest, handle_auth},
                               Handler{protocol::kViewRequest, handle_view}};

std::string known_types() {
  std::string out;
  for (const auto& h : kHandlers) out += (out.empty() ? "\"" : ", \"") + std::string(h.type) + "\"";
  return out;
}

}  // namespace

std::optional<ClientMessageError> handle_client_text(const params::ParamTable& table,
                                                     stream::Room& room, std::string_view text,
                                                     ClientAuth* auth, ClientView* view) {
  try {
    const json msg = params::parse_json_text(text);
    if (!msg.is_object())
      throw params::ParamError("", "a message is a JSON object with a \"type\"");
    const auto type = msg.find("type");
    if (type == msg.end() || !type->is_string())
      throw params::ParamError("/type", "a message needs a string \"type\"");
    MessageContext context{table, room, auth, view};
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
    if (type == msg.end() || !type->is_string() || *type != protocol::kAuthRequest)
      throw params::ParamError("/type",
                               "the teacher's grid understands only "
                               "{\"type\":\"auth\",\"token\":\"<admin token>\"}");
    const auto t = msg.find("token");
    if (t == msg.end() || !t->is_string())
      throw params::ParamError("/token", "an auth message needs a string \"token\"");
    token = t->get<std::string>();
    return std::nullopt;
  } catch (const params::ParamError& e) {
    return ClientMessageError{e.what(), e.path()};
  } catch (const std::exception& e) {
    return ClientMessageError{e.what(), ""};
  }
}

}  // namespace litstream::net
