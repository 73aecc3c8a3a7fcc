// The scale section's epoll viewers (see epoll_crowd.hpp).
#include "bench/epoll_crowd.hpp"

#include <arpa/inet.h>
#include <fcntl.h>
#include <netinet/in.h>
#include <netinet/tcp.h>
#include <sys/epoll.h>
#include <sys/resource.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <stdexcept>

namespace litstream::bench {

namespace {

constexpr std::uint8_t kText = 0x1, kBinary = 0x2, kClose = 0x8, kPing = 0x9, kPong = 0xA;
constexpr std::uint8_t kMask[4] = {0x37, 0xfa, 0x21, 0x3d};

}  // namespace

struct EpollCrowd::Link {
  enum class Phase { Waiting, Connecting, Upgrading, Open, Ended };
  std::size_t index = 0;
  CrowdViewer viewer;
  Phase phase = Phase::Waiting;
  int fd = -1;
  std::string in;           // the upgrade reply, or a frame header (+ control payload) so far
  std::string out;          // bytes not yet accepted by the socket
  bool want_write = false;  // EPOLLOUT registered
  std::uint64_t skip = 0;   // data payload bytes still to read past
  std::uint8_t message_opcode = 0;  // of the data message being received
  bool message_fin = false;         // its current frame is the last one
};

EpollCrowd::EpollCrowd(std::uint16_t port, std::vector<CrowdViewer> viewers, int max_connecting)
    : port_(port), max_connecting_(max_connecting), frames_(viewers.size()) {
  for (std::size_t i = 0; i < viewers.size(); ++i) {
    auto l = std::make_unique<Link>();
    l->index = i;
    l->viewer = std::move(viewers[i]);
    links_.push_back(std::move(l));
  }
  epoll_fd_ = epoll_create1(EPOLL_CLOEXEC);
  if (epoll_fd_ < 0) throw std::runtime_error(std::string("epoll_create1: ") + strerror(errno));
  started_ = Clock::now();
  thread_ = std::thread([this] { run(); });
}

EpollCrowd::~EpollCrowd() {
  stop_ = true;
  thread_.join();
  for (auto& l : links_)
    if (l->fd >= 0) ::close(l->fd);
  ::close(epoll_fd_);
}

void EpollCrowd::raise_fd_limit() {
  rlimit r{};
  if (getrlimit(RLIMIT_NOFILE, &r) == 0 && r.rlim_cur < r.rlim_max) {
    r.rlim_cur = r.rlim_max;
    setrlimit(RLIMIT_NOFILE, &r);
  }
}

bool EpollCrowd::wait_upgraded(Clock::time_point deadline) const {
  while (Clock::now() < deadline) {
    if (upgraded_ == links_.size()) return true;
    if (ended_ > 0) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  return upgraded_ == links_.size();
}

double EpollCrowd::upgrade_seconds() const {
  return upgraded_ == links_.size() ? last_upgrade_ns_.load() / 1e9 : 0.0;
}

std::vector<std::uint32_t> EpollCrowd::frames() const {
  std::vector<std::uint32_t> out;
  out.reserve(frames_.size());
  for (const auto& f : frames_) out.push_back(f.load(std::memory_order_relaxed));
  return out;
}

std::string EpollCrowd::first_error() const {
  std::lock_guard lock(mutex_);
  return error_;
}

void EpollCrowd::run() {
  std::size_t next = 0;
  int connecting = 0;
  std::vector<epoll_event> events(1024);
  while (!stop_) {
    start_connects(next, connecting);
    const int n = epoll_wait(epoll_fd_, events.data(), int(events.size()), 20);
    for (int i = 0; i < n; ++i) on_event(*links_[events[i].data.u64], events[i].events, connecting);
  }
}

// Opens sockets until `max_connecting_` handshakes are under way or every viewer has one.
void EpollCrowd::start_connects(std::size_t& next, int& connecting) {
  while (next < links_.size() && connecting < max_connecting_) {
    Link& l = *links_[next++];
    l.fd = ::socket(AF_INET, SOCK_STREAM | SOCK_NONBLOCK | SOCK_CLOEXEC, 0);
    if (l.fd < 0) {
      end(l, std::string("socket: ") + strerror(errno));
      continue;
    }
    sockaddr_in addr{};
    addr.sin_family = AF_INET;
    addr.sin_port = htons(port_);
    addr.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    if (::connect(l.fd, reinterpret_cast<sockaddr*>(&addr), sizeof addr) < 0 &&
        errno != EINPROGRESS) {
      end(l, std::string("connect: ") + strerror(errno));
      continue;
    }
    l.phase = Link::Phase::Connecting;
    ++connecting;
    l.out = "GET " + l.viewer.target + " HTTP/1.1\r\nHost: 127.0.0.1:" + std::to_string(port_) +
            "\r\nUpgrade: websocket\r\nConnection: Upgrade\r\n"
            "Sec-WebSocket-Key: dGhlIHNhbXBsZSBub25jZQ==\r\nSec-WebSocket-Version: 13\r\n\r\n";
    epoll_event ev{};
    ev.events = EPOLLIN | EPOLLOUT;
    ev.data.u64 = l.index;
    l.want_write = true;
    epoll_ctl(epoll_fd_, EPOLL_CTL_ADD, l.fd, &ev);
  }
}

void EpollCrowd::on_event(Link& l, std::uint32_t events, int& connecting) {
  if (l.phase == Link::Phase::Ended) return;
  if (events & (EPOLLERR | EPOLLHUP)) {
    int err = 0;
    socklen_t len = sizeof err;
    getsockopt(l.fd, SOL_SOCKET, SO_ERROR, &err, &len);
    if (l.phase != Link::Phase::Open) --connecting;
    end(l, std::string("socket error: ") + strerror(err));
    return;
  }
  if (l.phase == Link::Phase::Connecting && (events & EPOLLOUT)) l.phase = Link::Phase::Upgrading;
  if (events & EPOLLOUT) flush(l);
  if (!(events & EPOLLIN) || l.phase == Link::Phase::Ended) return;
  char buf[65536];
  for (;;) {
    const ssize_t got = ::recv(l.fd, buf, sizeof buf, 0);
    if (got < 0 && (errno == EAGAIN || errno == EWOULDBLOCK)) return;
    if (got <= 0) {
      if (l.phase != Link::Phase::Open) --connecting;
      end(l, got == 0 ? "closed by the server" : std::string("recv: ") + strerror(errno));
      return;
    }
    if (l.phase == Link::Phase::Open) {
      read_frames(l, buf, std::size_t(got));
    } else {
      l.in.append(buf, std::size_t(got));
      if (!read_upgrade(l, connecting)) return;
    }
    if (l.phase == Link::Phase::Ended) return;
  }
}

// The 101 reply; then the rest of what came is frames. False when the link ended.
bool EpollCrowd::read_upgrade(Link& l, int& connecting) {
  const auto end_of_head = l.in.find("\r\n\r\n");
  if (end_of_head == std::string::npos) return true;
  --connecting;
  if (l.in.rfind("HTTP/1.1 101", 0) != 0) {
    end(l, "upgrade refused: " + l.in.substr(0, l.in.find("\r\n")));
    return false;
  }
  const std::string rest = l.in.substr(end_of_head + 4);
  l.in.clear();
  l.phase = Link::Phase::Open;
  last_upgrade_ns_ =
      std::chrono::duration_cast<std::chrono::nanoseconds>(Clock::now() - started_).count();
  ++upgraded_;
  if (!l.viewer.first_text.empty()) send_frame(l, kText, l.viewer.first_text);
  read_frames(l, rest.data(), rest.size());
  return l.phase != Link::Phase::Ended;
}

// Server frames are unmasked: a 2-byte header, a 2- or 8-byte length, the payload. Data
// payloads are skipped unread; a control frame's (at most 125 bytes) is kept to answer it.
void EpollCrowd::read_frames(Link& l, const char* p, std::size_t n) {
  while (n > 0 && l.phase == Link::Phase::Open) {
    if (l.skip > 0) {
      const auto k = std::size_t(std::min<std::uint64_t>(l.skip, n));
      l.skip -= k;
      p += k;
      n -= k;
      if (l.skip == 0 && l.message_fin && l.message_opcode == kBinary) ++frames_[l.index];
      continue;
    }
    // Gathers bytes into `in` until it holds `want`; false while more must come.
    const auto fill = [&](std::size_t want) {
      const std::size_t take = std::min(want - std::min(want, l.in.size()), n);
      l.in.append(p, take);
      p += take;
      n -= take;
      return l.in.size() >= want;
    };
    if (!fill(2)) continue;
    const auto b0 = std::uint8_t(l.in[0]);
    const std::uint8_t len7 = std::uint8_t(l.in[1]) & 0x7f;
    const std::size_t head = 2 + (len7 == 126 ? 2 : len7 == 127 ? 8 : 0);
    if (!fill(head)) continue;
    std::uint64_t length = len7;
    if (len7 >= 126) {
      length = 0;
      for (std::size_t i = 2; i < head; ++i) length = (length << 8) | std::uint8_t(l.in[i]);
    }
    const std::uint8_t opcode = b0 & 0x0f;
    if (opcode & 0x08) {  // control: wait for its payload, then answer
      if (length > 125 || !fill(head + std::size_t(length))) {
        if (length > 125) end(l, "control frame over 125 bytes");
        continue;
      }
      const std::string payload = l.in.substr(head, std::size_t(length));
      l.in.clear();
      if (opcode == kPing) send_frame(l, kPong, payload);
      if (opcode == kClose) {
        send_frame(l, kClose, payload.substr(0, 2));
        end(l, "closed by the server (close frame)");
      }
      continue;
    }
    l.in.clear();
    if (opcode != 0) l.message_opcode = opcode;
    l.message_fin = (b0 & 0x80) != 0;
    l.skip = length;
    if (length == 0 && l.message_fin && l.message_opcode == kBinary) ++frames_[l.index];
  }
}

// A masked client frame, as every client must send.
void EpollCrowd::send_frame(Link& l, std::uint8_t opcode, const std::string& payload) {
  std::string f;
  f.push_back(char(0x80 | opcode));
  if (payload.size() < 126) {
    f.push_back(char(0x80 | payload.size()));
  } else {
    f.push_back(char(0x80 | 126));
    f.push_back(char((payload.size() >> 8) & 0xff));
    f.push_back(char(payload.size() & 0xff));
  }
  f.append(reinterpret_cast<const char*>(kMask), 4);
  for (std::size_t i = 0; i < payload.size(); ++i) f.push_back(char(payload[i] ^ kMask[i % 4]));
  l.out += f;
  flush(l);
}

void EpollCrowd::flush(Link& l) {
  if (l.phase == Link::Phase::Connecting || l.phase == Link::Phase::Ended) return;
  while (!l.out.empty()) {
    const ssize_t sent = ::send(l.fd, l.out.data(), l.out.size(), MSG_NOSIGNAL);
    if (sent < 0) {
      if (errno == EAGAIN || errno == EWOULDBLOCK) break;
      end(l, std::string("send: ") + strerror(errno));
      return;
    }
    l.out.erase(0, std::size_t(sent));
  }
  const bool want = !l.out.empty();
  if (want == l.want_write) return;
  epoll_event ev{};
  ev.events = EPOLLIN | (want ? EPOLLOUT : 0u);
  ev.data.u64 = l.index;
  epoll_ctl(epoll_fd_, EPOLL_CTL_MOD, l.fd, &ev);
  l.want_write = want;
}

void EpollCrowd::end(Link& l, const std::string& why) {
  if (l.phase == Link::Phase::Ended) return;
  l.phase = Link::Phase::Ended;
  if (l.fd >= 0) {
    epoll_ctl(epoll_fd_, EPOLL_CTL_DEL, l.fd, nullptr);
    ::close(l.fd);
    l.fd = -1;
  }
  ++ended_;
  std::lock_guard lock(mutex_);
  if (error_.empty()) error_ = "viewer " + std::to_string(l.index) + ": " + why;
}

}  // namespace litstream::bench
