#include "ws/stream.hpp"

#include <boost/beast/core/flat_buffer.hpp>
#include <boost/beast/core/tcp_stream.hpp>
#include <boost/beast/websocket/stream.hpp>

namespace litstream::ws {

namespace asio = boost::asio;
namespace beast = boost::beast;
namespace websocket = beast::websocket;
using tcp = asio::ip::tcp;

struct Stream::Impl {
  explicit Impl(tcp::socket&& socket) : ws(std::move(socket)) {}
  explicit Impl(asio::any_io_executor executor) : ws(std::move(executor)) {}
  websocket::stream<beast::tcp_stream> ws;
  beast::flat_buffer buffer;  // the last message read
};

Stream::Stream(tcp::socket&& socket) : impl_(std::make_unique<Impl>(std::move(socket))) {}

Stream::Stream(asio::any_io_executor executor)
    : impl_(std::make_unique<Impl>(std::move(executor))) {}

Stream::~Stream() = default;

asio::any_io_executor Stream::get_executor() { return impl_->ws.get_executor(); }

tcp::socket& Stream::socket() { return beast::get_lowest_layer(impl_->ws).socket(); }

void Stream::accept(const UpgradeRequest& req, std::size_t read_limit,
                    std::function<void(beast::http::fields&)> decorate, Done done) {
  auto& ws = impl_->ws;
  ws.set_option(websocket::stream_base::timeout::suggested(beast::role_type::server));
  ws.set_option(websocket::stream_base::decorator(
      [decorate = std::move(decorate)](websocket::response_type& res) { decorate(res); }));
  ws.read_message_max(read_limit);
  // One WebSocket frame per message: with auto_fragment on, Beast cuts every message at its
  // 4 KiB write buffer, so a 32 KiB JPEG took 8 frames and 8 sendmsg calls. Unfragmented, a
  // server frame (never masked) goes out as header + payload in one gathered write.
  ws.auto_fragment(false);
  ws.async_accept(req, std::move(done));
}

void Stream::connect(const tcp::endpoint& server, std::chrono::milliseconds timeout, Done done) {
  auto& tcp_stream = beast::get_lowest_layer(impl_->ws);
  if (timeout.count() > 0) tcp_stream.expires_after(timeout);
  tcp_stream.async_connect(server, [this, done = std::move(done)](beast::error_code ec) {
    beast::get_lowest_layer(impl_->ws).expires_never();
    if (!ec) socket().set_option(tcp::no_delay(true), ec);
    done(ec);
  });
}

void Stream::handshake(const std::string& host, const std::string& target, const Headers& headers,
                       std::size_t read_limit, bool keepalive, Done done) {
  auto& ws = impl_->ws;
  if (keepalive)
    ws.set_option(websocket::stream_base::timeout::suggested(beast::role_type::client));
  ws.set_option(websocket::stream_base::decorator([headers](websocket::request_type& req) {
    for (const auto& [name, value] : headers) req.set(name, value);
  }));
  ws.read_message_max(read_limit);
  ws.async_handshake(host, target, std::move(done));
}

void Stream::read(Transferred done) {
  impl_->buffer.clear();
  impl_->ws.async_read(impl_->buffer, std::move(done));
}

std::string_view Stream::message() const {
  const auto data = impl_->buffer.cdata();
  return {static_cast<const char*>(data.data()), data.size()};
}

bool Stream::got_text() const { return impl_->ws.got_text(); }

void Stream::write(asio::const_buffer data, bool text, Transferred done) {
  impl_->ws.text(text);
  impl_->ws.async_write(data, std::move(done));
}

void Stream::close(const websocket::close_reason& reason, Done done) {
  impl_->ws.async_close(reason, std::move(done));
}

int Stream::close_code() const { return static_cast<int>(impl_->ws.reason().code); }

}  // namespace litstream::ws
