#include "net/listener.hpp"

#include "log.hpp"
#include "net/http_session.hpp"

namespace litstream::net {

Listener::Listener(asio::io_context& ioc, tcp::endpoint endpoint, ServerState& state)
    : ioc_(ioc), acceptor_(asio::make_strand(ioc)), state_(state) {
  acceptor_.open(endpoint.protocol());
  acceptor_.set_option(asio::socket_base::reuse_address(true));
  acceptor_.bind(endpoint);
  acceptor_.listen(asio::socket_base::max_listen_connections);
}

void Listener::run() { do_accept(); }

void Listener::stop() {
  asio::post(acceptor_.get_executor(), [self = shared_from_this()] {
    beast::error_code ignored;
    self->acceptor_.close(ignored);
  });
}

void Listener::do_accept() {
  acceptor_.async_accept(asio::make_strand(ioc_),
                         beast::bind_front_handler(&Listener::on_accept, shared_from_this()));
}

void Listener::on_accept(beast::error_code ec, tcp::socket socket) {
  if (ec == asio::error::operation_aborted || !acceptor_.is_open()) return;
  if (ec) {
    log::warn("net", "accept: " + ec.message());
  } else {
    beast::error_code ignored;
    socket.set_option(tcp::no_delay(true), ignored);
    auto session = std::make_shared<HttpSession>(std::move(socket), state_);
    state_.add_session(session);
    session->run();
  }
  do_accept();
}

}  // namespace litstream::net
