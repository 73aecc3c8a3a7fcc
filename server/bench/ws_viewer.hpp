// Bench viewers: Beast async WebSocket clients, all on one io_context run by one thread of
// the bench process. A viewer records when each JPEG (or, in browser mode, each frame state)
// arrives and with which params version, and can send params patches; the bench's main thread
// waits on it with deadlines. Like the student's page, it can follow the class's render
// setting (the "render" of a "class" message).
#pragma once

#include <boost/asio/executor_work_guard.hpp>
#include <boost/asio/io_context.hpp>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <deque>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "stream/tier.hpp"
#include "ws/stream.hpp"

namespace litstream::bench {

using Clock = std::chrono::steady_clock;

class Viewer : public std::enable_shared_from_this<Viewer> {
 public:
  Viewer(boost::asio::io_context& ioc, std::uint16_t port, std::string target);
  void start();                      // any thread
  void send_text(std::string text);  // any thread; queued, one write at a time
  void close();                      // any thread
  // From now on, a "class" message's "render" switches this viewer as the page would:
  // "browser" or "auto" to binary frame states, "server" to JPEGs. Any thread.
  void follow_class_render();

  bool wait_open(Clock::time_point deadline);
  // The first params version above `after` the server announced, or nullopt (timeout, error
  // reply, closed).
  std::optional<std::uint64_t> wait_params_after(std::uint64_t after, Clock::time_point deadline);
  // When the first JPEG with params version >= `version` arrived, or nullopt.
  std::optional<Clock::time_point> wait_frame_version(std::uint64_t version,
                                                      Clock::time_point deadline);
  std::uint64_t params_version() const;
  // Until the server confirmed that this viewer is drawn by `render` ("server" or "browser",
  // its "view" reply); false on timeout or a closed viewer.
  bool wait_render(const std::string& render, Clock::time_point deadline);
  std::size_t frames_between(Clock::time_point a, Clock::time_point b) const;
  double mean_bytes_between(Clock::time_point a, Clock::time_point b) const;
  // Every frame so far: when it arrived, its bytes, params version and quality tier.
  struct Arrival {
    Clock::time_point at;
    std::uint32_t bytes = 0;
    std::uint64_t version = 0;
    stream::Tier tier = stream::Tier::Full;
  };
  std::vector<Arrival> arrivals() const;
  bool failed() const;
  bool finished() const;      // closed or failed: no more reads pending
  std::string error() const;  // why it failed, or the last server "error" message

 private:
  void on_connect(boost::beast::error_code ec);
  void on_handshake(boost::beast::error_code ec);
  void do_read();
  void on_read(boost::beast::error_code ec, std::size_t bytes);
  void pump();
  void fail(const std::string& what, boost::beast::error_code ec);
  void follow_render(const std::string& render);  // io thread: a view request as the page's
  // A frame (JPEG or frame state) of `bytes` with params `version` arrived.
  void record_arrival(Clock::time_point now, std::size_t bytes, std::uint64_t version);

  ws::Stream ws_;
  const std::uint16_t port_;
  const std::string target_;
  std::deque<std::string> outbox_;  // io thread only
  bool writing_ = false;
  bool open_io_ = false;
  bool closing_ = false;
  bool follow_class_ = false;       // io thread
  std::uint64_t meta_version_ = 0;  // version from the last "frame" metadata (io thread)
  std::uint8_t meta_tier_ = 0;      // its tier (stream::Tier), io thread

  mutable std::mutex mutex_;
  std::condition_variable cv_;
  bool open_ = false, failed_ = false, finished_ = false;
  std::string error_;
  std::uint64_t params_version_ = 0;
  std::string render_ = "server";  // from the last "view" reply
  std::uint64_t frame_version_ = 0;
  Clock::time_point frame_version_first_;
  std::vector<Clock::time_point> arrivals_;  // bounded: kMaxArrivals
  std::vector<std::uint32_t> sizes_;
  std::vector<std::uint64_t> versions_;
  std::vector<std::uint8_t> tiers_;
};

// The io_context, its thread and the viewers on it.
class ViewerPool {
 public:
  ViewerPool();
  ~ViewerPool();  // closes every viewer (bounded wait), stops the thread
  ViewerPool(const ViewerPool&) = delete;
  ViewerPool& operator=(const ViewerPool&) = delete;

  std::shared_ptr<Viewer> add(std::uint16_t port, const std::string& target);
  // Closes every viewer and waits (at most `limit`) until their connections ended.
  void close_all(std::chrono::milliseconds limit);

 private:
  boost::asio::io_context ioc_;
  boost::asio::executor_work_guard<boost::asio::io_context::executor_type> guard_;
  std::vector<std::shared_ptr<Viewer>> viewers_;
  std::thread thread_;
};

}  // namespace litstream::bench
