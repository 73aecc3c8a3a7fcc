#include "ws/stream.hpp"

#include <sys/socket.h>
#include <sys/uio.h>

#include <algorithm>
#include <array>
#include <boost/asio/compose.hpp>
#include <boost/asio/write.hpp>
#include <boost/beast/core/flat_buffer.hpp>
#include <boost/beast/core/tcp_stream.hpp>
#include <boost/beast/websocket/stream.hpp>
#include <cerrno>
#include <functional>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "ws/frame_header.hpp"

namespace litstream::ws {

namespace asio = boost::asio;
namespace beast = boost::beast;
namespace websocket = beast::websocket;
using tcp = asio::ip::tcp;

namespace {

// Beast's TCP stream with two additions: Beast's writes wait for the rest of a raw message
// (below), and a teardown (the end of a close, found by Beast through ADL) that reads what the
// peer still sends until it closes its end. Beast 1.81's own teardown for a TCP socket stops
// after one read of at most 2 KiB: when it refuses an oversized message, most of that message
// is still unread, and a socket closed over unread bytes is reset by the kernel, so the peer
// loses the close frame (1009) just sent to it and sees the connection drop.
class TcpStream : public beast::tcp_stream {
 public:
  using beast::tcp_stream::tcp_stream;

  // The rest of a message that Stream::write_now() began, and Beast's writes that wait for it.
  struct RawRest {
    std::string header;                          // the frame's header (the payload is the caller's)
    std::vector<std::function<void()>> waiting;  // in the order Beast began them
  };

  // Every write of Beast's (a message, a ping, the pong or close frame it answers a peer with
  // from within a read, its own close after a protocol error) comes through here. While a raw
  // rest is in flight it waits for it: its bytes would otherwise go into the middle of that
  // message, since Beast knows nothing of it.
  template <class Buffers, class Handler>
  typename asio::async_result<std::decay_t<Handler>,
                              void(beast::error_code, std::size_t)>::return_type
  async_write_some(const Buffers& buffers, Handler&& handler) {
    return asio::async_initiate<Handler, void(beast::error_code, std::size_t)>(
        [this](auto h, const Buffers& b) {
          auto rest = raw_rest_.lock();
          if (!rest) {
            beast::tcp_stream& plain = *this;
            plain.async_write_some(b, std::move(h));
            return;
          }
          // std::function needs a copyable target; the handler is moved out once, when it runs.
          auto held = std::make_shared<decltype(h)>(std::move(h));
          rest->waiting.push_back([this, b, held] {
            beast::tcp_stream& plain = *this;
            plain.async_write_some(b, std::move(*held));
          });
        },
        handler, buffers);
  }

  // Held by the rest's own handler alone, so that a handler dropped unrun (its io_context
  // destroyed) takes Beast's waiting writes with it, and no cycle keeps a session alive.
  void hold(const std::shared_ptr<RawRest>& rest) { raw_rest_ = rest; }
  // The rest is written: Beast's writes go on, in their order.
  void release(RawRest& rest) {
    raw_rest_.reset();
    for (auto& start : std::exchange(rest.waiting, {})) start();
  }

 private:
  std::weak_ptr<RawRest> raw_rest_;
};

// How long, in all, a peer may go on sending after the close frames before its socket is closed
// anyway (tcp_stream's expiry: the read then fails with beast::error::timeout).
constexpr std::chrono::seconds kTeardownLimit{5};

class Teardown {
 public:
  Teardown(TcpStream& stream, beast::role_type role) : stream_(stream), role_(role) {}

  template <class Self>
  void operator()(Self& self, beast::error_code ec = {}, std::size_t = 0) {
    if (!started_) {
      started_ = true;
      // The server ends its side first (RFC 6455 7.1.1); a failure shows in the read below.
      if (role_ == beast::role_type::server)
        stream_.socket().shutdown(tcp::socket::shutdown_send, ec);
      stream_.expires_after(kTeardownLimit);  // for all the reads: a limit in total
    } else if (ec) {
      return finish(self, ec == asio::error::eof ? beast::error_code{} : ec);
    }
    stream_.async_read_some(asio::buffer(discard_.get(), kDiscardBytes), std::move(self));
  }

 private:
  template <class Self>
  void finish(Self& self, beast::error_code ec) {
    stream_.expires_never();
    beast::error_code ignored;
    if (role_ == beast::role_type::client)
      stream_.socket().shutdown(tcp::socket::shutdown_send, ignored);
    stream_.socket().close(ignored);
    self.complete(ec);
  }

  static constexpr std::size_t kDiscardBytes = 16384;
  TcpStream& stream_;
  beast::role_type role_;
  bool started_ = false;
  std::unique_ptr<char[]> discard_ = std::make_unique<char[]>(kDiscardBytes);
};

template <class Handler>
void async_teardown(beast::role_type role, TcpStream& stream, Handler&& handler) {
  asio::async_compose<std::decay_t<Handler>, void(beast::error_code)>(Teardown(stream, role),
                                                                      handler, stream);
}

}  // namespace

struct Stream::Impl {
  explicit Impl(tcp::socket&& socket) : ws(std::move(socket)) {}
  explicit Impl(asio::any_io_executor executor) : ws(std::move(executor)) {}
  websocket::stream<TcpStream> ws;
  beast::flat_buffer buffer;  // the last message read
  bool caller_pings = false;  // watch_pongs(): no idle pings of Beast's
  // When write_now() leaves the message to Beast: Beast may be writing (or about to write)
  // something of its own. (The rest of a raw message holds Beast's writes: TcpStream.)
  bool peer_control = false;  // the peer sent a ping or close (Beast answers within a read)
  bool pinging = false;       // a ping() in flight
  bool closing = false;       // close() was called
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
  auto timeout = websocket::stream_base::timeout::suggested(beast::role_type::server);
  if (impl_->caller_pings) {  // the caller closes a viewer that stops answering
    timeout.idle_timeout = websocket::stream_base::none();
    timeout.keep_alive_pings = false;
  }
  ws.set_option(timeout);
  ws.set_option(websocket::stream_base::decorator(
      [decorate = std::move(decorate)](websocket::response_type& res) { decorate(res); }));
  ws.read_message_max(read_limit);
  // One WebSocket frame per message: with auto_fragment on, Beast cuts every message at its
  // 4 KiB write buffer, so a 32 KiB JPEG took 8 frames and 8 sendmsg calls. Unfragmented, a
  // server frame (never masked) goes out as header + payload in one gathered write.
  ws.auto_fragment(false);
  ws.async_accept(req, std::move(done));
}

void Stream::watch_pongs(std::function<void(std::string_view payload)> on_pong) {
  impl_->caller_pings = true;
  impl_->ws.control_callback([impl = impl_.get(), on_pong = std::move(on_pong)](
                                 websocket::frame_type kind, beast::string_view payload) {
    if (kind == websocket::frame_type::pong) on_pong({payload.data(), payload.size()});
    else impl->peer_control = true;
  });
}

void Stream::ping(const std::string& payload, Done done) {
  impl_->pinging = true;
  impl_->ws.async_ping(websocket::ping_data(payload.data(), payload.size()),
                       [impl = impl_.get(), done = std::move(done)](beast::error_code ec) {
                         impl->pinging = false;
                         done(ec);
                       });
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

bool Stream::write_now(asio::const_buffer data, bool text,
                       const std::function<Transferred()>& later) {
  Impl& impl = *impl_;
  // Beast's is_open() is false once it started a close of its own (a peer's close frame, a
  // protocol error, an oversized message), whose frame may still be going out.
  if (!impl.caller_pings || impl.peer_control || impl.pinging || impl.closing ||
      !impl.ws.is_open()) {
    write(data, text, later());
    return false;
  }
  const FrameHeader header(text, data.size());
  const std::size_t total = header.bytes().size() + data.size();
  iovec iov[2] = {{const_cast<char*>(header.bytes().data()), header.bytes().size()},
                  {const_cast<void*>(data.data()), data.size()}};
  msghdr msg{};
  msg.msg_iov = iov;
  msg.msg_iovlen = 2;
  const ssize_t sent = ::sendmsg(socket().native_handle(), &msg, MSG_DONTWAIT | MSG_NOSIGNAL);
  if (sent == static_cast<ssize_t>(total)) return true;
  if (sent <= 0) {
    if (sent == 0 || errno == EAGAIN || errno == EWOULDBLOCK || errno == EINTR) {
      write(data, text, later());  // nothing went: Beast waits for room as ever
    } else {
      const beast::error_code ec(errno, boost::system::system_category());
      asio::post(get_executor(), [done = later(), ec] { done(ec, 0); });
    }
    return false;
  }
  // Part went: the rest, raw, straight to the socket; Beast's writes meanwhile wait for it.
  auto rest = std::make_shared<TcpStream::RawRest>();
  rest->header = header.bytes();
  const auto went = static_cast<std::size_t>(sent);
  const std::size_t header_went = std::min(went, rest->header.size());
  const std::array<asio::const_buffer, 2> left = {asio::buffer(rest->header) + header_went,
                                                  data + (went - header_went)};
  impl.ws.next_layer().hold(rest);
  asio::async_write(socket(), left,
                    [&impl, rest, size = data.size(), done = later()](beast::error_code ec,
                                                                      std::size_t) mutable {
                      impl.ws.next_layer().release(*rest);  // before `done` writes the next
                      done(ec, ec ? 0 : size);
                    });
  return false;
}

void Stream::close(const websocket::close_reason& reason, Done done) {
  impl_->closing = true;
  impl_->ws.async_close(reason, std::move(done));
}

int Stream::close_code() const { return static_cast<int>(impl_->ws.reason().code); }

}  // namespace litstream::ws
