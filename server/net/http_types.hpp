// Beast aliases and JSON error replies shared by the net sessions. Include only from net/*.cpp.
#pragma once

#include <boost/asio/ip/tcp.hpp>
#include <boost/asio/strand.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/http.hpp>
#include <boost/beast/websocket.hpp>
#include <string>
#include <string_view>

namespace litstream::net {

namespace beast = boost::beast;
namespace http = beast::http;
namespace websocket = beast::websocket;
namespace asio = boost::asio;
using tcp = asio::ip::tcp;

using Request = http::request<http::string_body>;
using Response = http::response<http::string_body>;

inline constexpr char kServerName[] = "litstream/0.1";

inline beast::string_view bsv(std::string_view s) { return {s.data(), s.size()}; }

// {"error": message, "path": path} with the given status.
Response json_error(http::status status, unsigned version, bool keep_alive,
                    std::string_view message, std::string_view path = "");

Response json_response(http::status status, unsigned version, bool keep_alive, std::string body);

// Headers every HTTP answer carries: a Content-Security-Policy that allows only this origin
// (and its WebSocket), no MIME sniffing, no referrer, no framing of the page elsewhere.
void add_security_headers(Response& res);

}  // namespace litstream::net
