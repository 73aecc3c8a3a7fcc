// Accepts TCP connections and starts an HttpSession for each, on its own strand.
#pragma once

#include <memory>

#include "net/http_types.hpp"
#include "net/server_state.hpp"

namespace litstream::net {

class Listener : public std::enable_shared_from_this<Listener> {
 public:
  // Binds and listens; throws boost::system::system_error naming the address on failure.
  Listener(asio::io_context& ioc, tcp::endpoint endpoint, ServerState& state);
  tcp::endpoint local_endpoint() const { return acceptor_.local_endpoint(); }
  void run();
  void stop();  // stop accepting (thread safe)

 private:
  void do_accept();
  void on_accept(beast::error_code ec, tcp::socket socket);

  asio::io_context& ioc_;
  tcp::acceptor acceptor_;
  ServerState& state_;
};

}  // namespace litstream::net
