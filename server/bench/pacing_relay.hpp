// A slow link on loopback, for the tests and the bench's `links` section (this kernel has no
// netem or tbf): a TCP relay on 127.0.0.1 that passes client -> server bytes as they come and
// server -> client bytes at a set rate, each delayed by a set time. It reads from the server
// only as fast as the rate allows, through small socket buffers, so the server's socket fills
// as it would on the slow link itself (the relay's own buffering does not hide it). Threads:
// one accepting, three per connection (up, paced read, delayed write).
#pragma once

#include <atomic>
#include <chrono>
#include <cstdint>
#include <memory>
#include <mutex>
#include <thread>
#include <vector>

namespace litstream::bench {

struct LinkShape {
  double bits_per_second = 2e6;
  std::chrono::milliseconds delay{40};  // server -> client, on top of the rate
};

class PacingRelay {
 public:
  // Listens on 127.0.0.1 (a free port) and relays each connection to 127.0.0.1:`target_port`.
  // Throws std::runtime_error when it cannot listen.
  PacingRelay(std::uint16_t target_port, LinkShape shape);
  ~PacingRelay();  // ends every connection and joins every thread
  PacingRelay(const PacingRelay&) = delete;
  PacingRelay& operator=(const PacingRelay&) = delete;

  std::uint16_t port() const { return port_; }
  const LinkShape& shape() const { return shape_; }

 private:
  struct Connection;
  void accept_loop();

  const std::uint16_t target_port_;
  const LinkShape shape_;
  int listen_fd_ = -1;
  std::uint16_t port_ = 0;
  std::atomic<bool> stopping_{false};
  std::mutex mutex_;  // guards connections_
  std::vector<std::unique_ptr<Connection>> connections_;
  std::thread acceptor_;
};

}  // namespace litstream::bench
