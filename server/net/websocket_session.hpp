// One WebSocket viewer: frames (a "frame" text message, then the JPEG as a binary message), or
// in browser mode frame states instead (docs/browser-rendering.md); params broadcasts, stats
// once a second, errors; reads {"type":"params"|"auth"|"view",...}.
// The outbox is bounded: one pending frame or frame state (latest wins), the latest params and
// stats, and at most a few error messages, so a slow or stalled client costs no more than that.
// Messages beyond --patch-rate a second are dropped, answered by one "rate limited" error.
#pragma once

#include <atomic>
#include <boost/asio/steady_timer.hpp>
#include <deque>
#include <memory>
#include <mutex>
#include <string>

#include "net/client_message.hpp"
#include "net/http_types.hpp"
#include "net/rate_limiter.hpp"
#include "net/server_state.hpp"
#include "stream/subscriber.hpp"
#include "ws/stream.hpp"

namespace litstream::net {

class WebsocketSession : public std::enable_shared_from_this<WebsocketSession>,
                         public stream::Subscriber,
                         public Closable {
 public:
  WebsocketSession(tcp::socket&& socket, ServerState& state, std::shared_ptr<stream::Room> room);
  ~WebsocketSession() override;
  void run(Request req);

  stream::ViewMode view_mode() const override { return view_.load(std::memory_order_relaxed); }
  void on_frame(stream::FramePtr frame) override;
  void on_frame_state(stream::FrameStatePtr state) override;
  void on_params(stream::ParamsStatePtr state) override;
  void shutdown() override;
  void on_room_closed() override;  // the room was deleted: close (1001, "room deleted")
  void on_render_error(const std::string& message) override;     // one "error" message, path ""
  void on_class_state(const stream::ClassState& held) override;  // one "class" message

 private:
  void on_accept(beast::error_code ec);
  void do_read();
  void on_read(beast::error_code ec, std::size_t bytes);
  void handle_text(const std::string& text);
  void apply_view(stream::ViewMode mode);  // strand: switch, confirm, get one of the new kind
  void send_error(const std::string& message, const std::string& path,
                  std::optional<std::chrono::milliseconds> retry_after = std::nullopt);
  bool admit_message();  // strand: within the rate limit? (says so once when not)
  void kick();           // any thread, mutex_ held
  // A text message to send (the oldest dropped beyond kMaxPendingText); any thread.
  void queue_text(std::string text);
  void queue_text_locked(std::string text);  // mutex_ held
  void pump();                               // strand: start the next write
  void on_write(beast::error_code ec, std::size_t bytes);
  void start_stats();
  void finish();    // strand: leave the room, once
  void do_close();  // strand: send the close frame
  void write_text();
  void write_state(bool as_json);
  // A frame (JPEG) or frame state of `bytes` went out: `counter` and this viewer's stats.
  void count_frame_sent(std::atomic<std::uint64_t>& counter, std::size_t bytes);

  ws::Stream ws_;
  asio::any_io_executor strand_;
  ServerState& state_;
  std::shared_ptr<stream::Room> room_;
  asio::steady_timer stats_timer_;
  std::string peer_;    // address:port, for the log
  std::string client_;  // address, for the auth throttle

  std::atomic<stream::ViewMode> view_{stream::ViewMode::Server};  // written on the strand

  std::mutex mutex_;  // the outbox
  stream::FramePtr pending_frame_;
  stream::FrameStatePtr pending_state_;
  stream::ParamsStatePtr pending_params_;
  std::deque<std::string> pending_text_;
  std::string pending_stats_;
  bool writing_ = false;
  bool open_ = false;
  bool closing_ = false;
  std::uint64_t params_version_sent_ = 0;

  // the write in progress (strand only)
  enum class Sending { Text, Meta, Jpeg, State };
  Sending sending_ = Sending::Text;
  stream::FramePtr sending_frame_;
  stream::FrameStatePtr sending_state_;
  std::string sending_text_;
  bool finished_ = false;
  bool close_sent_ = false;
  std::string close_reason_ = "server shutting down";  // strand only
  ClientAuth auth_;      // write permission from an auth message (strand only)
  RateLimiter limiter_;  // client messages (strand only)
  // No second "rate limited" error before this: a flood that the server takes longer than one
  // refill tick to read still gets one error, not one per refilled token (strand only).
  RateLimiter::Clock::time_point next_rate_notice_{};

  // per-second stats (strand only)
  std::uint64_t frames_window_ = 0;
  std::uint64_t bytes_window_ = 0;
  std::chrono::steady_clock::time_point window_start_;
  std::uint64_t frames_sent_ = 0;
  std::uint64_t frames_dropped_ = 0;  // guarded by mutex_
  bool counted_ = false;
};

}  // namespace litstream::net
