#include "bench/pacing_relay.hpp"

#include <arpa/inet.h>
#include <netinet/in.h>
#include <netinet/tcp.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <condition_variable>
#include <cstring>
#include <deque>
#include <stdexcept>
#include <string>

namespace litstream::bench {

namespace {

using Clock = std::chrono::steady_clock;

// Small buffers on the relay's sockets: what the kernel holds for it stays a few kB, so the
// paced reads are what the server's socket drains at.
constexpr int kSocketBuffer = 8 * 1024;
constexpr std::size_t kChunk = 1024;
// Bytes read from the server and not yet written to a client that stopped reading: beyond
// this the paced reads wait too (the link's own queue is bounded).
constexpr std::size_t kMaxInFlight = 256 * 1024;

void set_buffers(int fd) {
  const int size = kSocketBuffer;
  (void)::setsockopt(fd, SOL_SOCKET, SO_RCVBUF, &size, sizeof size);
  (void)::setsockopt(fd, SOL_SOCKET, SO_SNDBUF, &size, sizeof size);
  const int one = 1;
  (void)::setsockopt(fd, IPPROTO_TCP, TCP_NODELAY, &one, sizeof one);
}

sockaddr_in loopback(std::uint16_t port) {
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_port = htons(port);
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  return a;
}

bool write_all(int fd, const char* data, std::size_t size) {
  while (size > 0) {
    const ssize_t n = ::send(fd, data, size, MSG_NOSIGNAL);
    if (n <= 0) return false;
    data += n;
    size -= static_cast<std::size_t>(n);
  }
  return true;
}

}  // namespace

// One relayed connection: its two sockets and the server -> client bytes on their way.
struct PacingRelay::Connection {
  Connection(int client, int server, LinkShape shape)
      : client_fd(client), server_fd(server), shape(shape) {}
  ~Connection() {
    close_both();
    for (auto* t : {&up, &paced, &delayed})
      if (t->joinable()) t->join();
    ::close(client_fd);
    ::close(server_fd);
  }

  void start() {
    up = std::thread([this] { copy_up(); });
    paced = std::thread([this] { read_paced(); });
    delayed = std::thread([this] { write_delayed(); });
  }

  // Either side ended (or the relay stops): both sockets end, every thread returns.
  void close_both() {
    ::shutdown(client_fd, SHUT_RDWR);
    ::shutdown(server_fd, SHUT_RDWR);
    std::lock_guard lock(mutex);
    ended = true;
    cv.notify_all();
  }

  void copy_up() {
    char buf[16 * 1024];
    for (;;) {
      const ssize_t n = ::recv(client_fd, buf, sizeof buf, 0);
      if (n <= 0 || !write_all(server_fd, buf, static_cast<std::size_t>(n))) break;
    }
    close_both();
  }

  // Reads the server at the link's rate: a chunk, then no further read until the chunk's
  // time on the wire has passed; the chunk arrives at that time plus the delay.
  void read_paced() {
    const double bytes_per_second = shape.bits_per_second / 8.0;
    auto wire_free = Clock::now();
    for (;;) {
      std::string chunk(kChunk, '\0');
      const ssize_t n = ::recv(server_fd, chunk.data(), chunk.size(), 0);
      if (n <= 0) break;
      chunk.resize(static_cast<std::size_t>(n));
      wire_free = std::max(wire_free, Clock::now()) +
                  std::chrono::duration_cast<Clock::duration>(
                      std::chrono::duration<double>(static_cast<double>(n) / bytes_per_second));
      std::unique_lock lock(mutex);
      in_flight += chunk.size();
      queue.push_back({wire_free + shape.delay, std::move(chunk)});
      cv.notify_all();
      cv.wait_until(lock, wire_free, [&] { return ended; });
      cv.wait(lock, [&] { return ended || in_flight < kMaxInFlight; });
      if (ended) break;
    }
    std::lock_guard lock(mutex);
    reader_done = true;
    cv.notify_all();
  }

  void write_delayed() {
    std::unique_lock lock(mutex);
    for (;;) {
      cv.wait(lock, [&] { return ended || !queue.empty() || reader_done; });
      if (ended || (queue.empty() && reader_done)) break;
      const auto due = queue.front().due;
      if (cv.wait_until(lock, due, [&] { return ended; })) break;
      Delayed next = std::move(queue.front());
      queue.pop_front();
      lock.unlock();
      const bool ok = write_all(client_fd, next.bytes.data(), next.bytes.size());
      lock.lock();
      in_flight -= next.bytes.size();
      cv.notify_all();
      if (!ok) break;
    }
    lock.unlock();
    close_both();
  }

  struct Delayed {
    Clock::time_point due;
    std::string bytes;
  };
  const int client_fd;
  const int server_fd;
  const LinkShape shape;
  std::mutex mutex;  // guards everything below
  std::condition_variable cv;
  std::deque<Delayed> queue;
  std::size_t in_flight = 0;
  bool reader_done = false;
  bool ended = false;
  std::thread up, paced, delayed;
};

PacingRelay::PacingRelay(std::uint16_t target_port, LinkShape shape)
    : target_port_(target_port), shape_(shape) {
  listen_fd_ = ::socket(AF_INET, SOCK_STREAM | SOCK_CLOEXEC, 0);
  if (listen_fd_ < 0)
    throw std::runtime_error("relay: socket: " + std::string(std::strerror(errno)));
  set_buffers(listen_fd_);  // the accepted sockets inherit them
  sockaddr_in a = loopback(0);
  socklen_t len = sizeof a;
  if (::bind(listen_fd_, reinterpret_cast<sockaddr*>(&a), sizeof a) != 0 ||
      ::listen(listen_fd_, 64) != 0 ||
      ::getsockname(listen_fd_, reinterpret_cast<sockaddr*>(&a), &len) != 0) {
    const std::string why = std::strerror(errno);
    ::close(listen_fd_);
    throw std::runtime_error("relay: listen: " + why);
  }
  port_ = ntohs(a.sin_port);
  acceptor_ = std::thread([this] { accept_loop(); });
}

PacingRelay::~PacingRelay() {
  stopping_ = true;
  ::shutdown(listen_fd_, SHUT_RDWR);
  acceptor_.join();
  ::close(listen_fd_);
  std::lock_guard lock(mutex_);
  connections_.clear();  // each ends its sockets and joins its threads
}

void PacingRelay::accept_loop() {
  while (!stopping_) {
    const int client = ::accept4(listen_fd_, nullptr, nullptr, SOCK_CLOEXEC);
    if (client < 0) {
      if (errno == EINTR || errno == ECONNABORTED) continue;
      return;  // the listening socket was shut down
    }
    set_buffers(client);
    const int server = ::socket(AF_INET, SOCK_STREAM | SOCK_CLOEXEC, 0);
    if (server >= 0) set_buffers(server);  // before connect: the window starts small
    const sockaddr_in target = loopback(target_port_);
    if (server < 0 ||
        ::connect(server, reinterpret_cast<const sockaddr*>(&target), sizeof target) != 0) {
      if (server >= 0) ::close(server);
      ::close(client);
      continue;
    }
    auto c = std::make_unique<Connection>(client, server, shape_);
    c->start();
    std::lock_guard lock(mutex_);
    connections_.push_back(std::move(c));
  }
}

}  // namespace litstream::bench
