// The few ways an HTTP answer is made (as Beast's advanced_server handle_request does with its
// local makers), and the headers every answer carries, set in one place. Include only from
// net/*.cpp.
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <string_view>

#include "net/http_types.hpp"

namespace litstream::net {

// What an answer takes from its request.
struct ReplyTo {
  unsigned version = 11;
  bool keep_alive = false;
};
inline ReplyTo reply_to(const Request& req) { return {req.version(), req.keep_alive()}; }

// A body of `content_type`; Cache-Control: no-store unless `cache_control` says otherwise.
Response body_response(ReplyTo to, http::status status, std::string_view content_type,
                       std::string body, std::string_view cache_control = "no-store");
// A JSON document (no-store).
Response json_response(ReplyTo to, http::status status, const nlohmann::json& body);
// {"error": message, "path": path}: what every refusal looks like.
Response json_error(ReplyTo to, http::status status, std::string_view message,
                    std::string_view path = "");
// No body (204, or a preflight answer).
Response empty_response(ReplyTo to, http::status status);

// 405 with Allow: `allow`.
Response method_not_allowed(const Request& req, std::string_view allow);
// The media type of the request's Content-Type, lower case, without parameters ("" if none).
std::string media_type(const Request& req);

// What every answer carries, whichever way it leaves (HttpSession::write, the MJPEG header,
// the WebSocket handshake): Server, a Content-Security-Policy that allows only this origin
// (and its WebSocket), no MIME sniffing, no referrer, no framing of the page elsewhere.
void set_common_headers(http::fields& headers);

}  // namespace litstream::net
