// One WebSocket over TCP, either end: the server's sessions (viewers, the teacher's grid) and
// the programs that watch a server as a browser would (litstream-probe, the bench's viewers,
// the integration tests' client). Beast's websocket::stream behind plain callbacks: its
// asynchronous operations are templates instantiated per handler type, which cost each of
// those files 25-30 CPU-s to compile; behind this class they are compiled once, in stream.cpp.
//
// Like Beast's stream: one read and one write may be in flight at a time, and every call is
// made on the stream's executor (a session's strand), where the callbacks run too.
#pragma once

#include <boost/asio/any_io_executor.hpp>
#include <boost/asio/buffer.hpp>
#include <boost/asio/ip/tcp.hpp>
#include <boost/beast/core/error.hpp>
#include <boost/beast/http/fields.hpp>
#include <boost/beast/http/message.hpp>
#include <boost/beast/http/string_body.hpp>
#include <boost/beast/websocket/rfc6455.hpp>
#include <chrono>
#include <cstddef>
#include <functional>
#include <memory>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace litstream::ws {

class Stream {
 public:
  using Done = std::function<void(boost::beast::error_code)>;
  using Transferred = std::function<void(boost::beast::error_code, std::size_t bytes)>;
  using Headers = std::vector<std::pair<std::string, std::string>>;
  using UpgradeRequest = boost::beast::http::request<boost::beast::http::string_body>;

  // The server's end: a connection whose HTTP upgrade request was read (accept() answers it).
  explicit Stream(boost::asio::ip::tcp::socket&& socket);
  // The client's end, not connected yet (connect(), then handshake()).
  explicit Stream(boost::asio::any_io_executor executor);
  ~Stream();
  Stream(const Stream&) = delete;
  Stream& operator=(const Stream&) = delete;

  boost::asio::any_io_executor get_executor();
  // The TCP socket: for what comes before connect() (open, bind, buffer sizes), the peer's
  // address, and closing it outright (a pending read then completes with an error).
  boost::asio::ip::tcp::socket& socket();

  // Server: answers `req` (its answer's headers set by `decorate`), with Beast's suggested
  // server timeouts (idle pings, a bounded close handshake), messages read up to `read_limit`
  // bytes (a longer one ends the connection with 1009, message_too_big), and each message
  // written as one WebSocket frame (see stream.cpp).
  void accept(const UpgradeRequest& req, std::size_t read_limit,
              std::function<void(boost::beast::http::fields&)> decorate, Done done);
  // Server, before accept(): the caller keeps the connection alive itself (ping(), a
  // PingTracker) instead of Beast's idle pings; `on_pong` gets each pong's payload, from
  // within a read, so a read must be pending for pongs to be seen.
  void watch_pongs(std::function<void(std::string_view payload)> on_pong);
  // A ping with `payload` (at most 125 bytes). One at a time: the next only after `done`.
  // It waits for a message being written to finish.
  void ping(const std::string& payload, Done done);

  // Client: connects (TCP_NODELAY on), failing after `timeout` (0: no limit of its own).
  void connect(const boost::asio::ip::tcp::endpoint& server, std::chrono::milliseconds timeout,
               Done done);
  // Client: the upgrade request for `target` with Host: `host` and `headers` (Origin, say);
  // messages are read up to `read_limit` bytes. With `keepalive`, Beast's suggested client
  // timeouts (idle pings, a bounded close handshake) apply from then on.
  void handshake(const std::string& host, const std::string& target, const Headers& headers,
                 std::size_t read_limit, bool keepalive, Done done);

  // Reads one whole message; then message() and got_text() describe it, until the next read.
  void read(Transferred done);
  std::string_view message() const;
  bool got_text() const;

  // Writes `data` (which must stay valid until `done`) as one text or binary message.
  void write(boost::asio::const_buffer data, bool text, Transferred done);
  // Server, after watch_pongs(), no write() in flight: the same message framed here and sent
  // with one non-blocking sendmsg, without Beast's write machinery (an operation, its
  // allocations and two completion hops). True when the socket took all of it: done, `done`
  // is not called. False when it goes on asynchronously, `done` at its end: by Beast's write()
  // when nothing could go now, when a ping or close of Beast's is in flight or begun, or once
  // the peer sent a control frame (Beast may be answering it); the rest by a raw write when the
  // socket took part, and every write of Beast's meanwhile waits for that rest (a ping(), a
  // close(), the pong or close frame it answers the peer with). The bytes are write()'s.
  // `later` makes that `done` only then, so the common case allocates no handler.
  bool write_now(boost::asio::const_buffer data, bool text,
                 const std::function<Transferred()>& later);

  // The closing handshake: a close frame with `reason`; `done` once it is answered or timed
  // out. The pending read then completes with websocket::error::closed.
  void close(const boost::beast::websocket::close_reason& reason, Done done);
  // The code of the peer's close frame (0 if none came).
  int close_code() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace litstream::ws
