// One WebSocket viewer: frames (a "frame" text message, then the JPEG as a binary message), or
// in browser mode frame states instead (docs/browser-rendering.md); params broadcasts, stats
// once a second, errors; reads {"type":"params"|"auth"|"view",...}.
// Its outbox (net/outbox.hpp) is bounded: one pending frame or frame state (latest wins), the
// latest params and stats, and at most a few control messages (errors, answers), so a slow or
// stalled client costs no more than that.
// Messages beyond --patch-rate a second are dropped, answered by one "rate limited" error.
// A ping every 2 s (--ping-interval) measures the round trip; a viewer that misses 3 pongs in a
// row is closed outright (ws/ping_tracker.hpp), even while a write to it is stalled.
#pragma once

#include <atomic>
#include <boost/asio/steady_timer.hpp>
#include <memory>
#include <string>
#include <variant>

#include "net/client_address.hpp"
#include "net/client_message.hpp"
#include "net/http_types.hpp"
#include "net/outbox.hpp"
#include "net/rate_limiter.hpp"
#include "net/server_state.hpp"
#include "net/viewer_link.hpp"
#include "stream/link_meter.hpp"
#include "stream/subscriber.hpp"
#include "ws/ping_tracker.hpp"
#include "ws/stream.hpp"

namespace litstream::net {

class WebsocketSession : public std::enable_shared_from_this<WebsocketSession>,
                         public stream::Subscriber,
                         public Closable {
 public:
  // `client`: resolved from the upgrade request (net/request_client.hpp).
  WebsocketSession(tcp::socket&& socket, ServerState& state, std::shared_ptr<stream::Room> room,
                   ClientAddress client);
  ~WebsocketSession() override;
  void run(Request req);

  stream::ViewMode view_mode() const override { return view_.load(std::memory_order_relaxed); }
  stream::Tier frame_tier(stream::FrameRole role) const override { return link_.frame_tier(role); }
  void on_frame(stream::FramePtr frame) override;
  void on_frame_state(stream::FrameStatePtr state) override;
  void on_params(stream::ParamsStatePtr state) override;
  void on_shader(stream::ShaderStatePtr state) override;  // one "shader" message
  void shutdown() override;
  void on_room_closed() override;  // the room was deleted: close (1001, "room deleted")
  void on_render_error(const std::string& message) override;     // one "error" message, path ""
  void on_class_state(const stream::ClassState& held) override;  // one "class" message
  std::optional<stream::ViewerReport> report() const override;

 private:
  // The outbox's keys, sent in this order after the control messages.
  enum class Lane { Params, Frame, State, Stats };
  // Text (control messages, stats), a params state, a frame (meta, then JPEG), a frame state.
  using Message =
      std::variant<std::string, stream::ParamsStatePtr, stream::FramePtr, stream::FrameStatePtr>;
  using ViewerOutbox = Outbox<Message, Lane>;
  using Next = ViewerOutbox::Next;
  using Step = ViewerOutbox::Step;

  void on_accept(beast::error_code ec);
  void do_read();
  void on_read(beast::error_code ec, std::size_t bytes);
  void handle_text(const std::string& text);
  void apply_view(stream::ViewMode mode);  // strand: switch, confirm, get one of the new kind
  void send_error(const std::string& message, const std::string& path,
                  std::optional<std::chrono::milliseconds> retry_after = std::nullopt);
  bool admit_message();  // strand: within the rate limit? (says so once when not)
  // A control message to send (the oldest dropped beyond kMaxControl); any thread.
  void queue_text(std::string text);
  // A frame or frame state (latest wins: a replaced one counts as dropped, and true); any thread.
  bool queue_picture(Lane lane, Message picture);
  void start_writing(ViewerOutbox::Put put);  // any thread: pump() if the chain is ours
  void pump();                                // strand, the chain held: start the next write
  void pump_within_cap();                     // strand: pump() once the client's cap allows
  void write_next(Next next);
  void write(std::string_view data, bool text);
  void on_write(beast::error_code ec, std::size_t bytes);
  void start_stats();
  // The heartbeat, on the strand: a tick every --ping-interval, a pong (seen within a read),
  // and the close after missed pongs, which closes the socket outright.
  void heartbeat();
  void on_pong(std::string_view payload);
  void close_unresponsive();
  void finish();    // strand: leave the room, once
  void do_close();  // strand: send the close frame
  // A frame (JPEG) or frame state of `bytes` went out: `counter` and this viewer's stats.
  void count_frame_sent(std::atomic<std::uint64_t>& counter, std::size_t bytes);

  ws::Stream ws_;
  asio::any_io_executor strand_;
  ServerState& state_;
  std::shared_ptr<stream::Room> room_;
  asio::steady_timer stats_timer_;
  asio::steady_timer ping_timer_;
  std::string peer_;    // for the log: address:port, or the client and the proxy it came via
  std::string client_;  // the client's address (after a trusted proxy's header): auth throttle

  std::atomic<stream::ViewMode> view_{stream::ViewMode::Server};  // written on the strand

  static constexpr std::size_t kMaxControl = 16;  // control messages waiting for a busy socket
  ViewerOutbox outbox_{kMaxControl};
  ViewerLink link_;               // its quality tier and cap (net/viewer_link.hpp)
  asio::steady_timer cap_timer_;  // holds the write chain while the cap says wait

  // the write in progress (strand only)
  enum class Sending { Text, Meta, Jpeg, State };
  Sending sending_ = Sending::Text;
  Message sending_message_;
  bool finished_ = false;
  bool close_sent_ = false;
  std::string close_reason_ = "server shutting down";  // strand only
  ClientAuth auth_;      // write permission from an auth message (strand only)
  RateLimiter limiter_;  // client messages (strand only)
  // No second "rate limited" error before this: a flood that the server takes longer than one
  // refill tick to read still gets one error, not one per refilled token (strand only).
  RateLimiter::Clock::time_point next_rate_notice_{};

  // what this viewer was sent and dropped, and its latest round trip (-1: none yet): for the
  // per-second stats, and report() on any thread
  stream::LinkMeter meter_;
  std::atomic<double> rtt_seconds_{-1.0};  // written on the strand
  ws::PingTracker pings_;                  // strand only
  bool counted_ = false;
};

}  // namespace litstream::net
