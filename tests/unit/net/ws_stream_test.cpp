// ws::Stream::write_now's partial writes, on a real loopback socket: when the socket takes only
// part of a message, the rest goes out raw, and nothing of Beast's (a pong or close it answers
// a peer with, a ping, its own close after a protocol error) may be sent in the middle of it.
// The peer here is a raw socket that parses the frames, so a cut-in shows as a broken message.
// Also the server's stop (net/viewer_link.hpp): lifting the unsent limit lets the rest finish.
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include <boost/asio/executor_work_guard.hpp>
#include <boost/asio/io_context.hpp>
#include <boost/asio/post.hpp>
#include <boost/beast/core/flat_buffer.hpp>
#include <boost/beast/http/read.hpp>
#include <chrono>
#include <cstdint>
#include <future>
#include <optional>
#include <string>
#include <thread>

#include "net/viewer_link.hpp"
#include "ws/stream.hpp"

namespace litstream::ws {
namespace {

namespace asio = boost::asio;
namespace beast = boost::beast;
using tcp = asio::ip::tcp;
using namespace std::chrono_literals;

constexpr auto kLimit = 10s;  // for anything that should happen at once: only a hang fails it

// A message far larger than the peer's 4 KiB receive buffer and the 16 kB the server's socket
// keeps unsent: the first sendmsg takes part of it.
std::string big_message(std::size_t size = 1 << 20) {
  std::string m(size, '\0');
  for (std::size_t i = 0; i < size; ++i) m[i] = static_cast<char>('a' + (i * 7 + i / 251) % 26);
  return m;
}

struct Frame {
  int opcode = -1;  // -1: none (the connection ended or the time ran out)
  bool fin = false;
  std::string payload;
};

// The browser's end, raw: blocking calls with a deadline each.
class Peer {
 public:
  explicit Peer(std::uint16_t port) : fd_(::socket(AF_INET, SOCK_STREAM, 0)) {
    const int small = 4096;  // a slow reader: the server's socket fills at once
    ::setsockopt(fd_, SOL_SOCKET, SO_RCVBUF, &small, sizeof small);
    sockaddr_in to{};
    to.sin_family = AF_INET;
    to.sin_port = htons(port);
    to.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    if (::connect(fd_, reinterpret_cast<sockaddr*>(&to), sizeof to) != 0)
      throw std::runtime_error("connect failed");
  }
  ~Peer() { ::close(fd_); }
  Peer(const Peer&) = delete;
  Peer& operator=(const Peer&) = delete;

  void send(const std::string& bytes) {
    ASSERT_EQ(::send(fd_, bytes.data(), bytes.size(), MSG_NOSIGNAL),
              static_cast<ssize_t>(bytes.size()));
  }
  // A client's frame (masked, as RFC 6455 requires of a client, unless `masked` is false).
  void send_frame(int opcode, const std::string& payload, bool masked = true) {
    std::string f;
    f += static_cast<char>(0x80 | opcode);
    f += static_cast<char>((masked ? 0x80 : 0) | payload.size());  // payloads under 126 bytes
    const char key[4] = {0x11, 0x22, 0x33, 0x44};
    if (masked) f.append(key, 4);
    for (std::size_t i = 0; i < payload.size(); ++i)
      f += masked ? static_cast<char>(payload[i] ^ key[i % 4]) : payload[i];
    send(f);
  }

  // Reads up to the end of the upgrade response.
  bool read_upgrade() {
    std::string got;
    while (got.find("\r\n\r\n") == std::string::npos) {
      char c;
      if (!read_exact(&c, 1)) return false;
      got += c;
    }
    return got.rfind("HTTP/1.1 101", 0) == 0;
  }

  Frame read_frame() {
    Frame f;
    unsigned char h[2];
    if (!read_exact(h, 2)) return f;
    std::uint64_t length = h[1] & 0x7f;
    if ((h[1] & 0x80) != 0) return f;  // a server's frame is never masked
    const int extra = length == 126 ? 2 : length == 127 ? 8 : 0;
    if (extra > 0) {
      unsigned char l[8];
      if (!read_exact(l, static_cast<std::size_t>(extra))) return f;
      length = 0;
      for (int i = 0; i < extra; ++i) length = (length << 8) | l[i];
    }
    if (length > (64u << 20)) return f;  // not a frame header: bytes from the middle of one
    f.payload.resize(length);
    if (!read_exact(f.payload.data(), length)) return Frame{};
    f.fin = (h[0] & 0x80) != 0;
    f.opcode = h[0] & 0x0f;
    return f;
  }

 private:
  bool read_exact(void* into, std::size_t size) {
    auto* p = static_cast<char*>(into);
    const auto deadline = std::chrono::steady_clock::now() + kLimit;
    while (size > 0) {
      pollfd pfd{fd_, POLLIN, 0};
      const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(
          deadline - std::chrono::steady_clock::now());
      if (left.count() <= 0 || ::poll(&pfd, 1, static_cast<int>(left.count())) <= 0) return false;
      const ssize_t got = ::recv(fd_, p, size, 0);
      if (got <= 0) return false;
      p += got;
      size -= static_cast<std::size_t>(got);
    }
    return true;
  }

  int fd_;
};

int close_code(const Frame& f) {
  if (f.payload.size() < 2) return 0;
  return (static_cast<unsigned char>(f.payload[0]) << 8) | static_cast<unsigned char>(f.payload[1]);
}

// A server Stream after its handshake, run on its own thread, with a read pending (as every
// session keeps one: Beast answers a peer's control frames within it) and pongs watched.
class StreamWriteNow : public ::testing::Test {
 protected:
  // Runs `f` on the stream's thread and waits for it.
  template <typename F>
  auto on_io(F f) {
    std::packaged_task<decltype(f())()> task(std::move(f));
    auto result = task.get_future();
    asio::post(io_, [&task] { task(); });
    return result.get();
  }

  void SetUp() override {
    tcp::acceptor acceptor(io_, {asio::ip::address_v4::loopback(), 0});
    peer_.emplace(acceptor.local_endpoint().port());
    tcp::socket socket = acceptor.accept();
    peer_->send(
        "GET /ws HTTP/1.1\r\nHost: localhost\r\nUpgrade: websocket\r\nConnection: Upgrade\r\n"
        "Sec-WebSocket-Key: dGhlIHNhbXBsZSBub25jZQ==\r\nSec-WebSocket-Version: 13\r\n\r\n");
    beast::flat_buffer buffer;
    Stream::UpgradeRequest req;
    beast::http::read(socket, buffer, req);
    fd_ = socket.native_handle();
    net::keep_unsent_small(fd_);  // as every viewer's socket: a write takes 16 kB, not megabytes
    stream_.emplace(std::move(socket));
    stream_->watch_pongs([](std::string_view) {});
    stream_->accept(
        req, 1 << 16, [](beast::http::fields&) {},
        [this](beast::error_code ec) {
          EXPECT_FALSE(ec) << ec.message();
          if (!ec) read_next();
        });
    runner_ = std::thread([this] { io_.run(); });
    ASSERT_TRUE(peer_->read_upgrade());
  }

  // Whatever is still in flight (after a failure) is dropped with the io_context.
  void TearDown() override {
    on_io([this] {
      beast::error_code ignored;
      stream_->socket().close(ignored);
    });
    io_.stop();
    runner_.join();
  }

  void read_next() {
    stream_->read([this](beast::error_code ec, std::size_t) {
      if (!ec) return read_next();
      read_error_.set_value(ec);
    });
  }

  // write_now of `message` (binary, kept in message_ until the end); true when it was done at
  // once. Its later end sets done_.
  bool write_now(std::string message) {
    message_ = std::move(message);
    return on_io([this] {
      return stream_->write_now(asio::buffer(message_), false, [this]() -> Stream::Transferred {
        return [this](beast::error_code ec, std::size_t bytes) { done_.set_value(ec ? 0 : bytes); };
      });
    });
  }

  // Reads the message write_now() sent: it must come whole.
  void read_the_message() {
    const Frame f = peer_->read_frame();
    EXPECT_EQ(f.opcode, 2);
    EXPECT_TRUE(f.fin);
    EXPECT_TRUE(f.payload == message_) << f.payload.size() << " bytes, not the message's";
  }
  Frame after_the_message() {  // and the frame after it
    read_the_message();
    return peer_->read_frame();
  }
  // write_now() of a big message, which the socket takes part of, then what `meanwhile` does;
  // the frame the peer reads after that message.
  template <typename F>
  Frame rest_then(F meanwhile) {
    if (write_now(big_message())) {
      ADD_FAILURE() << "the socket took the whole message";
      return {};
    }
    meanwhile();
    std::this_thread::sleep_for(200ms);  // the server reads what the peer sent, the rest waits
    return after_the_message();
  }

  asio::io_context io_;
  asio::executor_work_guard<asio::io_context::executor_type> work_ = asio::make_work_guard(io_);
  std::optional<Peer> peer_;
  std::optional<Stream> stream_;
  int fd_ = -1;
  std::string message_;
  std::thread runner_;
  std::promise<std::size_t> done_;  // write_now's later end: the message's bytes, 0 on an error
  std::promise<beast::error_code> read_error_;
};

TEST_F(StreamWriteNow, AMessageTheSocketTakesWholeIsDoneAtOnce) {
  EXPECT_TRUE(write_now("hello"));
  const Frame f = peer_->read_frame();
  EXPECT_EQ(f.opcode, 2);
  EXPECT_TRUE(f.fin);
  EXPECT_EQ(f.payload, "hello");
}

TEST_F(StreamWriteNow, APartlyTakenMessageIsFinishedWithTheSameBytes) {
  ASSERT_FALSE(write_now(big_message()));
  auto done = done_.get_future();
  read_the_message();
  ASSERT_EQ(done.wait_for(kLimit), std::future_status::ready);
  EXPECT_EQ(done.get(), message_.size());
}

// Beast answers a ping within its read, at once: without a wait, the pong went into the middle
// of the message's rest.
TEST_F(StreamWriteNow, APeersPingIsAnsweredAfterTheRest) {
  const Frame pong = rest_then([this] { peer_->send_frame(0x9, "p1"); });
  EXPECT_EQ(pong.opcode, 0xA);
  EXPECT_EQ(pong.payload, "p1");
}

TEST_F(StreamWriteNow, TheServersPingWaitsForTheRest) {
  const Frame ping =
      rest_then([this] { on_io([this] { stream_->ping("s1", [](beast::error_code) {}); }); });
  EXPECT_EQ(ping.opcode, 0x9);
  EXPECT_EQ(ping.payload, "s1");
}

TEST_F(StreamWriteNow, APeersCloseIsAnsweredAfterTheRest) {
  const Frame close =
      rest_then([this] { peer_->send_frame(0x8, std::string("\x03\xe8", 2)); });  // 1000
  EXPECT_EQ(close.opcode, 0x8);
  EXPECT_EQ(close_code(close), 1000);
}

// An unmasked frame from a client is a protocol error: Beast closes with 1002 on its own.
TEST_F(StreamWriteNow, BeastsOwnCloseGoesAfterTheRest) {
  const Frame close = rest_then([this] { peer_->send_frame(0x1, "unmasked", false); });
  EXPECT_EQ(close.opcode, 0x8);
  EXPECT_EQ(close_code(close), 1002);
}

// The session's stop (WebsocketSession::shutdown): with at most 16 kB unsent, the rest waits
// for a peer that is not reading; lifting the limit lets the kernel take it, so the close frame
// can follow without the peer having read anything.
TEST_F(StreamWriteNow, TheRestFinishesOnceTheUnsentLimitIsLifted) {
  const int big = 1 << 20;  // room for the whole message once the limit is gone
  ASSERT_EQ(::setsockopt(fd_, SOL_SOCKET, SO_SNDBUF, &big, sizeof big), 0);
  ASSERT_FALSE(write_now(big_message(256 << 10)));
  auto done = done_.get_future();
  EXPECT_EQ(done.wait_for(300ms), std::future_status::timeout) << "the limit held nothing back";
  on_io([this] { net::lift_unsent_limit(fd_); });
  ASSERT_EQ(done.wait_for(kLimit), std::future_status::ready) << "the rest still waits";
  EXPECT_EQ(done.get(), message_.size());
  on_io([this] {
    stream_->close(boost::beast::websocket::close_code::going_away, [](beast::error_code) {});
  });
  const Frame close = after_the_message();
  EXPECT_EQ(close.opcode, 0x8);
  EXPECT_EQ(close_code(close), 1001);
}

}  // namespace
}  // namespace litstream::ws
