// The scale section's viewers: thousands of WebSocket clients on one thread of the bench, with
// non-blocking sockets and epoll instead of Beast, so that the load client costs little beside
// the server it measures. Each does the HTTP upgrade, optionally sends one text message (the
// "view" request of a browser-mode viewer), counts the binary messages it receives (JPEGs or
// frame states) and answers the server's pings with pongs.
#pragma once

#include <atomic>
#include <chrono>
#include <cstdint>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

namespace litstream::bench {

struct CrowdViewer {
  std::string target;      // e.g. /api/rooms/scale-3/ws
  std::string first_text;  // sent once upgraded ("" for none)
};

class EpollCrowd {
 public:
  using Clock = std::chrono::steady_clock;

  // Connects every viewer to 127.0.0.1:port from a thread of its own, at most
  // `max_connecting` handshakes at a time (so the listen backlog is not overrun).
  EpollCrowd(std::uint16_t port, std::vector<CrowdViewer> viewers, int max_connecting = 200);
  ~EpollCrowd();  // stops the thread, closes every socket
  EpollCrowd(const EpollCrowd&) = delete;
  EpollCrowd& operator=(const EpollCrowd&) = delete;

  std::size_t size() const { return frames_.size(); }
  std::size_t upgraded() const { return upgraded_.load(); }
  std::size_t ended() const { return ended_.load(); }  // closed by the server or failed
  // Waits until every viewer upgraded (or one ended, or the deadline); true when all did.
  bool wait_upgraded(Clock::time_point deadline) const;
  // From the start to the last upgrade (0 until every viewer upgraded).
  double upgrade_seconds() const;
  // Binary messages received so far, per viewer.
  std::vector<std::uint32_t> frames() const;
  std::string first_error() const;

  // Raises this process's soft RLIMIT_NOFILE to the hard one (children inherit it).
  static void raise_fd_limit();

 private:
  struct Link;
  void run();
  void start_connects(std::size_t& next, int& connecting);
  void on_event(Link& l, std::uint32_t events, int& connecting);
  bool read_upgrade(Link& l, int& connecting);
  void read_frames(Link& l, const char* p, std::size_t n);
  void send_frame(Link& l, std::uint8_t opcode, const std::string& payload);
  void flush(Link& l);
  void end(Link& l, const std::string& why);

  const std::uint16_t port_;
  const int max_connecting_;
  std::vector<std::unique_ptr<Link>> links_;
  std::vector<std::atomic<std::uint32_t>> frames_;
  std::atomic<std::size_t> upgraded_{0}, ended_{0};
  std::atomic<bool> stop_{false};
  int epoll_fd_ = -1;
  Clock::time_point started_;
  std::atomic<std::int64_t> last_upgrade_ns_{0};  // since started_
  mutable std::mutex mutex_;                      // guards error_
  std::string error_;
  std::thread thread_;
};

}  // namespace litstream::bench
