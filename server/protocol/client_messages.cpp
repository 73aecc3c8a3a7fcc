#include "protocol/client_messages.hpp"

#include <cmath>

namespace litstream::protocol {

namespace {

using nlohmann::json;

// Reads the string member `key` of `msg` into `out` (left empty when absent); an error when it
// is there but no string.
std::optional<MessageError> read_string(const json& msg, const std::string& key,
                                        std::optional<std::string>& out) {
  const auto it = msg.find(key);
  if (it == msg.end()) return std::nullopt;
  if (!it->is_string()) return MessageError{"\"" + key + "\" must be a string", "/" + key};
  out = it->get<std::string>();
  return std::nullopt;
}

// "max_kbps" and "tier" of a view message (server-drawn viewers only).
std::optional<MessageError> read_link_choice(const json& msg, ViewRequest& view) {
  std::optional<std::string> tier;
  if (auto e = read_string(msg, "tier", tier)) return *e;
  const auto kbps = msg.find("max_kbps");
  if ((tier || kbps != msg.end()) && view.render != Renderer::Server)
    return MessageError{"\"max_kbps\" and \"tier\" are for \"render\": \"server\" only",
                        tier ? "/tier" : "/max_kbps"};
  if (tier && *tier != "full" && *tier != "auto")
    return MessageError{"\"tier\" is \"auto\" (follow the link, the default) or \"full\"", "/tier"};
  view.pin_full = tier == "full";
  if (kbps == msg.end()) return std::nullopt;
  if (!kbps->is_number()) return check_max_kbps(-1.0);
  if (auto e = check_max_kbps(kbps->get<double>())) return e;
  view.max_kbps = kbps->get<double>();
  return std::nullopt;
}

}  // namespace

Parsed<ParamsRequest> parse_params_request(const json& msg) {
  const auto patch = msg.find("patch");
  if (patch == msg.end())
    return MessageError{"a params message needs a \"patch\" (JSON merge patch)", "/patch"};
  return ParamsRequest{*patch};
}

Parsed<AuthRequest> parse_auth_request(const json& msg) {
  const auto token = msg.find("token");
  if (token == msg.end() || !token->is_string())
    return MessageError{"an auth message needs a string \"token\"", "/token"};
  return AuthRequest{token->get<std::string>()};
}

Parsed<ViewRequest> parse_view_request(const json& msg) {
  std::optional<std::string> render, format;
  if (auto e = read_string(msg, "render", render)) return *e;
  if (!render || (*render != "browser" && *render != "server"))
    return MessageError{"a view message needs \"render\": \"browser\" or \"server\"", "/render"};
  if (auto e = read_string(msg, "format", format)) return *e;
  if (format && *render == "server")
    return MessageError{"\"format\" is for \"render\": \"browser\" only", "/format"};
  if (format && *format != "binary" && *format != "json")
    return MessageError{"\"format\" is \"binary\" (the default) or \"json\"", "/format"};
  ViewRequest view;
  view.render = *render == "browser" ? Renderer::Browser : Renderer::Server;
  if (format) view.format = *format == "json" ? StateFormat::Json : StateFormat::Binary;
  if (auto e = read_link_choice(msg, view)) return *e;
  return view;
}

Parsed<ShaderRequest> parse_shader_request(const json& msg, bool with_type) {
  if (!msg.is_object())
    return MessageError{
        "a shader is a JSON object {\"lighting\": \"...\", \"deform\": \"...\"} (either or both)",
        ""};
  ShaderRequest request;
  for (const auto& [key, value] : msg.items()) {
    if (with_type && key == "type") continue;
    if (key != "lighting" && key != "deform")
      return MessageError{"unknown field '" + key + "'; a shader has \"lighting\" and \"deform\"",
                          "/" + key};
    if (!value.is_string() && !value.is_null())
      return MessageError{
          "\"" + key + "\" is the GLSL source as a string, or null for the lecture's", "/" + key};
    auto& slot = key == "lighting" ? request.lighting : request.deform;
    slot = value.is_null() ? std::optional<std::string>() : value.get<std::string>();
  }
  if (!request.lighting && !request.deform)
    return MessageError{"give \"lighting\", \"deform\" or both", ""};
  return request;
}

std::optional<MessageError> check_max_kbps(double kbps) {
  if (std::isfinite(kbps) && kbps >= kMinKbps && kbps <= kMaxKbps) return std::nullopt;
  return MessageError{"\"max_kbps\" is a number of kbit/s from " + std::to_string(int(kMinKbps)) +
                          " to " + std::to_string(int(kMaxKbps)),
                      "/max_kbps"};
}

}  // namespace litstream::protocol
