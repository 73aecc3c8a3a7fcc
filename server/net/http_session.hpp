// One HTTP/1.1 connection: reads requests with size limits (431 headers, 413 body), answers
// the REST API and static files, and hands WebSocket upgrades and MJPEG streams to their own
// sessions. One request at a time, on the connection's strand. Each request first passes the
// origin and rate checks of request_guard.hpp. Each request names its own client
// (net/request_client.hpp): a proxy may carry many students' requests on one connection.
#pragma once

#include <memory>
#include <optional>

#include "net/api.hpp"
#include "net/client_address.hpp"
#include "net/http_types.hpp"
#include "net/rate_limiter.hpp"
#include "net/server_state.hpp"

namespace litstream::net {

class HttpSession : public std::enable_shared_from_this<HttpSession>, public Closable {
 public:
  HttpSession(tcp::socket&& socket, ServerState& state);
  ~HttpSession() override;
  void run();
  void shutdown() override;

 private:
  void do_read();
  void on_read(beast::error_code ec, std::size_t bytes);
  void open_teacher(Request&& req, const Route& r, ClientAddress client);
  void dispatch(Request&& req);
  void send(Response&& res);  // any thread
  void write(std::shared_ptr<Response> res);
  void on_write(bool close, beast::error_code ec, std::size_t bytes);
  void linger_close();

  beast::tcp_stream stream_;
  asio::any_io_executor strand_;
  beast::flat_buffer buffer_;
  ServerState& state_;
  std::optional<http::request_parser<http::string_body>> parser_;
  std::shared_ptr<Response> writing_;
  std::array<char, 4096> drain_{};
  RateLimiter limiter_;    // state changes on this connection (but a proxy's clients': their own)
  tcp::endpoint peer_;     // the TCP peer: the client itself, or a proxy
  bool detached_ = false;  // the socket went to a WebSocket or MJPEG session
};

}  // namespace litstream::net
