// Every WebSocket message a client sends, defined once (docs/api.md describes the same): a
// struct per message with its type (kType), to_json (the bench, the probe and the tests build
// their messages so) and a parse function that gives the struct or what is wrong and where.
// The dispatch on "type" is the server's (net/client_message.cpp). A new message, such as
// {"type":"shader",...}: its struct, to_json and parse here, a line in message_types.hpp, a
// handler in net/client_message.cpp and its name in web_client/js/messages.js.
#pragma once

#include <optional>
#include <string>
#include <string_view>
#include <variant>

#include "protocol/wire.hpp"

namespace litstream::protocol {

// What is wrong with a message: `path` is the JSON pointer of the culprit ("" for all of it).
struct MessageError {
  std::string message;
  std::string path;
};

// A message read: the struct, or why it is refused.
template <typename Message>
using Parsed = std::variant<Message, MessageError>;

// {"type":"params","patch":{...}}: a JSON merge patch of the room's parameters.
struct ParamsRequest {
  static constexpr std::string_view kType = "params";
  nlohmann::json patch;  // checked against the parameters when it is applied
};

// {"type":"auth","token":"..."}: write permission for a protected room (on the teacher's grid:
// the admin token, to see the rooms at all).
struct AuthRequest {
  static constexpr std::string_view kType = "auth";
  std::string token;
};

// {"type":"view","render":"browser"|"server"[,"format":"binary"|"json"]}: JPEG frames, or frame
// states to draw in the browser (docs/browser-rendering.md).
enum class Renderer { Server, Browser };
enum class StateFormat { Binary, Json };
// For "server": "max_kbps" caps the viewer's rate (a metered link) and "tier":"full" pins the
// full quality tier (a projector); "tier":"auto" (the default) follows the link.
struct ViewRequest {
  static constexpr std::string_view kType = "view";
  Renderer render = Renderer::Server;
  std::optional<StateFormat> format;  // for Renderer::Browser only; absent: binary
  std::optional<double> max_kbps{};   // for Renderer::Server only; absent: no cap
  bool pin_full = false;              // for Renderer::Server only
};

// {"type":"shader","lighting":"..."|null,"deform":"..."|null}: the room's own shader files,
// either or both (null: back to the lecture's file), as PUT /api/rooms/{room}/shader takes
// them (whose body is the same without "type").
struct ShaderRequest {
  static constexpr std::string_view kType = "shader";
  // Absent: unchanged; nullopt inside: the lecture's; else the source.
  std::optional<std::optional<std::string>> lighting;
  std::optional<std::optional<std::string>> deform;
};

// A viewer's cap in kbit/s (WebSocket "max_kbps", MJPEG ?max_kbps=): within these bounds.
inline constexpr double kMinKbps = 64;
inline constexpr double kMaxKbps = 1'000'000;
std::optional<MessageError> check_max_kbps(double kbps);  // path "/max_kbps"

// Each reads a message whose "type" the caller matched already. Never throws.
Parsed<ParamsRequest> parse_params_request(const nlohmann::json& msg);
Parsed<AuthRequest> parse_auth_request(const nlohmann::json& msg);
Parsed<ViewRequest> parse_view_request(const nlohmann::json& msg);
// `with_type`: a WebSocket message ("type" allowed); else PUT's body.
Parsed<ShaderRequest> parse_shader_request(const nlohmann::json& msg, bool with_type = true);

inline void to_json(Json& j, const ParamsRequest& m) {
  j = Json{{"type", m.kType}, {"patch", m.patch}};
}

inline void to_json(Json& j, const AuthRequest& m) {
  j = Json{{"type", m.kType}, {"token", m.token}};
}

inline void to_json(Json& j, const ShaderRequest& m) {
  j = Json{{"type", m.kType}};
  const auto file = [&](const char* key, const std::optional<std::optional<std::string>>& f) {
    if (f) j[key] = *f ? Json(**f) : Json(nullptr);
  };
  file("lighting", m.lighting);
  file("deform", m.deform);
}

inline void to_json(Json& j, const ViewRequest& m) {
  j = Json{{"type", m.kType}, {"render", m.render == Renderer::Browser ? "browser" : "server"}};
  if (m.format) j["format"] = *m.format == StateFormat::Json ? "json" : "binary";
  if (m.max_kbps) j["max_kbps"] = *m.max_kbps;
  if (m.pin_full) j["tier"] = "full";
}

}  // namespace litstream::protocol
