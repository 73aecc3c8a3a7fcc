#include "net/responses.hpp"

#include <algorithm>
#include <cctype>

namespace litstream::net {

Response body_response(ReplyTo to, http::status status, std::string_view content_type,
                       std::string body, std::string_view cache_control) {
  Response res{status, to.version};
  res.set(http::field::content_type, bsv(content_type));
  if (!cache_control.empty()) res.set(http::field::cache_control, bsv(cache_control));
  res.keep_alive(to.keep_alive);
  res.body() = std::move(body);
  res.prepare_payload();
  return res;
}

Response json_response(ReplyTo to, http::status status, const nlohmann::json& body) {
  // Invalid UTF-8 (a client's bytes quoted in a message) is replaced, never thrown.
  return body_response(to, status, "application/json",
                       body.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace));
}

Response json_error(ReplyTo to, http::status status, std::string_view message,
                    std::string_view path) {
  return json_response(to, status, nlohmann::json{{"error", message}, {"path", path}});
}

Response empty_response(ReplyTo to, http::status status) {
  Response res{status, to.version};
  res.keep_alive(to.keep_alive);
  res.prepare_payload();
  return res;
}

Response method_not_allowed(const Request& req, std::string_view allow) {
  Response res = json_error(reply_to(req), http::status::method_not_allowed,
                            std::string(req.method_string()) +
                                " is not allowed here; allowed: " + std::string(allow));
  res.set(http::field::allow, bsv(allow));
  return res;
}

std::string media_type(const Request& req) {
  const auto it = req.find(http::field::content_type);
  if (it == req.end()) return {};
  std::string_view v(it->value().data(), it->value().size());
  v = v.substr(0, v.find(';'));
  while (!v.empty() && (v.back() == ' ' || v.back() == '\t')) v.remove_suffix(1);
  while (!v.empty() && (v.front() == ' ' || v.front() == '\t')) v.remove_prefix(1);
  std::string out(v);
  std::transform(out.begin(), out.end(), out.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return out;
}

void set_common_headers(http::fields& headers) {
  headers.set(http::field::server, kServerName);
  headers.set(
      "Content-Security-Policy",
      "default-src 'self'; script-src 'self'; style-src 'self'; img-src 'self' blob: data:; "
      "connect-src 'self' ws: wss:; worker-src 'self' blob:; frame-ancestors 'none'; "
      "base-uri 'none'; form-action 'self'");
  headers.set("X-Content-Type-Options", "nosniff");
  headers.set("Referrer-Policy", "no-referrer");
  headers.set(http::field::x_frame_options, "DENY");
}

}  // namespace litstream::net
