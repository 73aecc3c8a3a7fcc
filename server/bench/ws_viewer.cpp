// Bench WebSocket viewers (see ws_viewer.hpp).
#include "bench/ws_viewer.hpp"

#include <boost/asio/ip/tcp.hpp>
#include <boost/asio/post.hpp>
#include <boost/asio/strand.hpp>
#include <boost/beast/websocket/error.hpp>
#include <cstdlib>
#include <cstring>
#include <nlohmann/json.hpp>

#include "protocol/client_messages.hpp"
#include "protocol/messages.hpp"

namespace litstream::bench {

namespace asio = boost::asio;
namespace beast = boost::beast;
namespace websocket = beast::websocket;
using tcp = asio::ip::tcp;

namespace {
constexpr std::size_t kMaxArrivals = 1 << 18;

// "version":N in a frame metadata message, without a JSON parse (thousands a second).
std::optional<std::uint64_t> quick_version(const std::string& text) {
  const auto at = text.find("\"version\":");
  if (at == std::string::npos) return std::nullopt;
  char* end = nullptr;
  const auto v = std::strtoull(text.c_str() + at + 10, &end, 10);
  if (end == text.c_str() + at + 10) return std::nullopt;
  return v;
}

// "tier":"..." in a frame metadata message (stream/tier.hpp; absent: full).
std::uint8_t quick_tier(const std::string& text) {
  const auto at = text.find("\"tier\":\"");
  if (at == std::string::npos) return 0;
  for (std::size_t i = 0; i < stream::kTierCount; ++i)
    if (text.compare(at + 8, stream::kTierNames[i].size(), stream::kTierNames[i]) == 0)
      return static_cast<std::uint8_t>(i);
  return 0;
}
}  // namespace

Viewer::Viewer(asio::io_context& ioc, std::uint16_t port, std::string target)
    : ws_(asio::make_strand(ioc)), port_(port), target_(std::move(target)) {}

void Viewer::start() {
  asio::post(ws_.get_executor(), [self = shared_from_this()] {
    self->ws_.connect(tcp::endpoint(asio::ip::make_address("127.0.0.1"), self->port_),
                      std::chrono::seconds(10),
                      [self](beast::error_code ec) { self->on_connect(ec); });
  });
}

void Viewer::on_connect(beast::error_code ec) {
  if (ec) return fail("connect", ec);
  ws_.handshake("127.0.0.1:" + std::to_string(port_), target_, {}, 64u << 20, true,
                [self = shared_from_this()](beast::error_code e) { self->on_handshake(e); });
}

void Viewer::on_handshake(beast::error_code ec) {
  if (ec) return fail("handshake", ec);
  open_io_ = true;
  {
    std::lock_guard lock(mutex_);
    open_ = true;
  }
  cv_.notify_all();
  do_read();
  pump();
}

void Viewer::do_read() {
  ws_.read(
      [self = shared_from_this()](beast::error_code ec, std::size_t n) { self->on_read(ec, n); });
}

void Viewer::on_read(beast::error_code ec, std::size_t bytes) {
  if (ec) {
    if (closing_ || ec == websocket::error::closed) {
      std::lock_guard lock(mutex_);
      finished_ = true;
      cv_.notify_all();
      return;
    }
    return fail("read", ec);
  }
  const auto now = Clock::now();
  if (ws_.got_text()) {
    const std::string text(ws_.message());
    if (protocol::has_type(text, protocol::FrameMessage::kType)) {
      if (auto v = quick_version(text)) meta_version_ = *v;
      meta_tier_ = quick_tier(text);
    } else if (protocol::has_type(text, protocol::StateMessage::kType)) {  // a JSON frame state
      if (auto v = quick_version(text)) record_arrival(now, bytes, *v);
    } else {
      const auto msg = nlohmann::json::parse(text, nullptr, false);
      if (msg.is_object() && msg.contains("type")) {
        const auto& type = msg["type"];
        if (type == protocol::ParamsMessage::kType && msg.contains("version")) {
          std::lock_guard lock(mutex_);
          params_version_ = std::max(params_version_, msg["version"].get<std::uint64_t>());
          cv_.notify_all();
        } else if (type == protocol::ClassMessage::kType) {
          const auto render = msg.find("render");
          if (follow_class_ && render != msg.end() && render->is_string())
            follow_render(render->get<std::string>());
        } else if (type == protocol::ViewReply::kType) {
          std::lock_guard lock(mutex_);
          const auto render = msg.find("render");
          render_ = render != msg.end() && render->is_string() ? render->get<std::string>() : "?";
          cv_.notify_all();
        } else if (type == protocol::ErrorMessage::kType) {
          std::lock_guard lock(mutex_);
          error_ = "server error: " + msg.value("error", std::string("?")) + " at " +
                   msg.value("path", std::string("?"));
          cv_.notify_all();
        }
      }
    }
  } else {
    // A binary frame state ("LSF1", its params version a double at byte 16), else a JPEG
    // announced by the "frame" message before it.
    std::uint64_t version = meta_version_;
    const std::string_view message = ws_.message();
    if (bytes >= 24 && message.starts_with("LSF1")) {
      double v = 0.0;
      std::memcpy(&v, message.data() + 16, sizeof v);
      version = std::uint64_t(v);
    }
    record_arrival(now, bytes, version);
  }
  do_read();
}

void Viewer::follow_class_render() {
  asio::post(ws_.get_executor(), [self = shared_from_this()] { self->follow_class_ = true; });
}

void Viewer::follow_render(const std::string& render) {
  const bool browser = render == "browser" || render == "auto";
  send_text(protocol::wire_text(protocol::ViewRequest{
      browser ? protocol::Renderer::Browser : protocol::Renderer::Server, std::nullopt}));
}

void Viewer::record_arrival(Clock::time_point now, std::size_t bytes, std::uint64_t version) {
  std::lock_guard lock(mutex_);
  if (arrivals_.size() < kMaxArrivals) {
    arrivals_.push_back(now);
    sizes_.push_back(std::uint32_t(bytes));
    versions_.push_back(version);
    tiers_.push_back(meta_tier_);
  }
  if (version > frame_version_) {
    frame_version_ = version;
    frame_version_first_ = now;
  }
  cv_.notify_all();
}

void Viewer::send_text(std::string text) {
  asio::post(ws_.get_executor(), [self = shared_from_this(), t = std::move(text)]() mutable {
    self->outbox_.push_back(std::move(t));
    self->pump();
  });
}

void Viewer::pump() {
  if (!open_io_ || writing_ || closing_ || outbox_.empty()) return;
  writing_ = true;
  ws_.write(asio::buffer(outbox_.front()), true,
            [self = shared_from_this()](beast::error_code ec, std::size_t) {
              self->writing_ = false;
              self->outbox_.pop_front();
              if (ec) return self->fail("write", ec);
              self->pump();
            });
}

void Viewer::close() {
  asio::post(ws_.get_executor(), [self = shared_from_this()] {
    if (self->closing_) return;
    self->closing_ = true;
    if (!self->open_io_) {
      beast::error_code ignored;
      self->ws_.socket().close(ignored);
      std::lock_guard lock(self->mutex_);
      self->finished_ = true;
      self->cv_.notify_all();
      return;
    }
    // A close handshake; the pending read completes with `closed` (or the timeout fires).
    self->ws_.close(websocket::close_code::normal, [self](beast::error_code) {});
  });
}

void Viewer::fail(const std::string& what, beast::error_code ec) {
  std::lock_guard lock(mutex_);
  if (!failed_ && !closing_) error_ = what + ": " + ec.message();
  failed_ = !closing_;
  finished_ = true;
  cv_.notify_all();
}

bool Viewer::wait_open(Clock::time_point deadline) {
  std::unique_lock lock(mutex_);
  cv_.wait_until(lock, deadline, [&] { return open_ || finished_; });
  return open_ && !failed_;
}

std::optional<std::uint64_t> Viewer::wait_params_after(std::uint64_t after,
                                                       Clock::time_point deadline) {
  std::unique_lock lock(mutex_);
  const std::string error_before = error_;
  cv_.wait_until(lock, deadline,
                 [&] { return params_version_ > after || finished_ || error_ != error_before; });
  if (params_version_ > after) return params_version_;
  return std::nullopt;
}

std::optional<Clock::time_point> Viewer::wait_frame_version(std::uint64_t version,
                                                            Clock::time_point deadline) {
  std::unique_lock lock(mutex_);
  cv_.wait_until(lock, deadline, [&] { return frame_version_ >= version || finished_; });
  if (frame_version_ >= version) return frame_version_first_;
  return std::nullopt;
}

bool Viewer::wait_render(const std::string& render, Clock::time_point deadline) {
  std::unique_lock lock(mutex_);
  cv_.wait_until(lock, deadline, [&] { return render_ == render || finished_; });
  return render_ == render && !finished_;
}

std::uint64_t Viewer::params_version() const {
  std::lock_guard lock(mutex_);
  return params_version_;
}

std::size_t Viewer::frames_between(Clock::time_point a, Clock::time_point b) const {
  std::lock_guard lock(mutex_);
  std::size_t n = 0;
  for (const auto& t : arrivals_) n += (t >= a && t < b);
  return n;
}

double Viewer::mean_bytes_between(Clock::time_point a, Clock::time_point b) const {
  std::lock_guard lock(mutex_);
  double sum = 0, n = 0;
  for (std::size_t i = 0; i < arrivals_.size(); ++i)
    if (arrivals_[i] >= a && arrivals_[i] < b) sum += sizes_[i], n += 1;
  return n ? sum / n : 0.0;
}

std::vector<Viewer::Arrival> Viewer::arrivals() const {
  std::lock_guard lock(mutex_);
  std::vector<Arrival> out(arrivals_.size());
  for (std::size_t i = 0; i < out.size(); ++i)
    out[i] = {arrivals_[i], sizes_[i], versions_[i], static_cast<stream::Tier>(tiers_[i])};
  return out;
}

bool Viewer::failed() const {
  std::lock_guard lock(mutex_);
  return failed_;
}

bool Viewer::finished() const {
  std::lock_guard lock(mutex_);
  return finished_;
}

std::string Viewer::error() const {
  std::lock_guard lock(mutex_);
  return error_;
}

ViewerPool::ViewerPool() : guard_(asio::make_work_guard(ioc_)), thread_([this] { ioc_.run(); }) {}

ViewerPool::~ViewerPool() {
  close_all(std::chrono::milliseconds(2000));
  guard_.reset();
  ioc_.stop();
  thread_.join();
}

std::shared_ptr<Viewer> ViewerPool::add(std::uint16_t port, const std::string& target) {
  auto v = std::make_shared<Viewer>(ioc_, port, target);
  viewers_.push_back(v);
  v->start();
  return v;
}

void ViewerPool::close_all(std::chrono::milliseconds limit) {
  for (auto& v : viewers_) v->close();
  const auto deadline = Clock::now() + limit;
  for (auto& v : viewers_)
    while (!v->finished() && Clock::now() < deadline)
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
  viewers_.clear();
}

}  // namespace litstream::bench
