// Beast aliases shared by the net sessions. Include only from net/*.cpp.
#pragma once

#include <boost/asio/ip/tcp.hpp>
#include <boost/asio/strand.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/http.hpp>
#include <boost/beast/websocket/error.hpp>    // websocket::error, for the sessions
#include <boost/beast/websocket/rfc6455.hpp>  // websocket::is_upgrade, close codes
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

inline constexpr char kServerName[] = "litstream/" LITSTREAM_VERSION;  // from CMake's project()

inline beast::string_view bsv(std::string_view s) { return {s.data(), s.size()}; }

}  // namespace litstream::net
