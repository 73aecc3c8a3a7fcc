#include "net/websocket_session.hpp"

#include <cmath>

#include "log.hpp"
#include "net/client_message.hpp"
#include "net/request_client.hpp"
#include "net/request_guard.hpp"
#include "net/responses.hpp"
#include "net/shader_api.hpp"
#include "protocol/messages.hpp"
#include "stream/room.hpp"

namespace litstream::net {

WebsocketSession::WebsocketSession(tcp::socket&& socket, ServerState& state,
                                   std::shared_ptr<stream::Room> room, ClientAddress client)
    : ws_(std::move(socket)), strand_(ws_.get_executor()), state_(state), room_(std::move(room)),
      stats_timer_(strand_), ping_timer_(strand_), client_(client.address), cap_timer_(strand_),
      limiter_(state.config().patch_rate, state.config().patch_rate) {
  beast::error_code ec;
  const auto ep = ws_.socket().remote_endpoint(ec);
  peer_ = ec ? client_ : client_label(client, ep);
  keep_unsent_small(ws_.socket().native_handle());
}

WebsocketSession::~WebsocketSession() {
  if (counted_) state_.metrics().viewers_ws.fetch_sub(1);
  state_.remove_viewer(*room_);
  state_.remove_session(this);
}

void WebsocketSession::run(Request req) {
  // Pongs arrive within reads, which hold the session: `this` outlives every call.
  ws_.watch_pongs([this](std::string_view payload) { on_pong(payload); });
  // The HTTP session already ran on this strand; the handshake continues here.
  ws_.accept(req, state_.config().ws_message_limit, set_common_headers,
             beast::bind_front_handler(&WebsocketSession::on_accept, shared_from_this()));
}

void WebsocketSession::on_accept(beast::error_code ec) {
  if (ec) {
    log::debug("ws", "handshake with " + peer_ + " failed: " + ec.message());
    return finish();
  }
  counted_ = true;
  state_.metrics().viewers_ws.fetch_add(1);
  // The handshake's write held the outbox's chain: its end takes the next step, as every write's.
  auto first = outbox_.take();
  if (first.step == Step::Close) {  // the server stopped during the handshake
    do_close();
    return do_read();
  }
  room_->subscribe(shared_from_this());
  log::info("ws", "viewer " + peer_ + " joined room " + room_->name() + " (" +
                      std::to_string(room_->viewers()) + " viewers)");
  start_stats();
  heartbeat();
  do_read();
  write_next(std::move(first));
}

void WebsocketSession::do_read() {
  ws_.read(beast::bind_front_handler(&WebsocketSession::on_read, shared_from_this()));
}

void WebsocketSession::on_read(beast::error_code ec, std::size_t) {
  if (ec) {
    if (ec == websocket::error::message_too_big)
      log::info("ws", "viewer " + peer_ + " sent a message over " +
                          std::to_string(state_.config().ws_message_limit) +
                          " bytes: closed (1009)");
    else if (ec != websocket::error::closed && ec != asio::error::operation_aborted)
      log::debug("ws", "viewer " + peer_ + ": " + ec.message());
    return finish();
  }
  if (!admit_message()) return do_read();
  if (!ws_.got_text()) {
    send_error("binary messages are not understood; send JSON text", "");
    return do_read();
  }
  handle_text(std::string(ws_.message()));
  do_read();
}

void WebsocketSession::handle_text(const std::string& text) {
  if (!auth_.check)
    auth_.check = [this](std::string_view token) {
      const auto check = state_.token_access(*room_, token, client_);
      ClientAuth::Verdict v;
      // An open room takes anyone's changes (unless locked): any token but the admin's still
      // counts as a wrong one, so that the lock cannot be used to guess the admin token.
      v.ok = check.access == ServerState::Access::Ok ||
             (!room_->is_protected() && check.access == ServerState::Access::WrongToken);
      v.admin = check.admin;
      if (check.access == ServerState::Access::Throttled) v.retry_after = check.retry_after;
      return v;
    };
  const bool could_write = auth_.may_write;
  ClientView view;
  ClientShader shader;
  auto err = handle_client_text(state_.table(), *room_, text, &auth_, &view, &shader);
  if (view.requested) {
    link_.choose(view.max_kbps, view.pin_full);
    apply_view(*view.requested);
  }
  if (shader.requested) {
    // Checked and built later: a refusal comes back as an error with the student's lines; a
    // change reaches this viewer as every viewer, as a "shader" message.
    change_shader(state_, room_, *shader.requested,
                  [self = shared_from_this()](http::status status, const nlohmann::json& body) {
                    if (status == http::status::ok) return;
                    protocol::ErrorMessage e{body.value("error", std::string()), "", std::nullopt};
                    if (body.contains("errors")) e.errors = body["errors"];
                    self->queue_text(protocol::wire_text(e));
                  });
  }
  if (!auth_.reply.empty()) {
    if (!auth_.may_write && !auth_.retry_after) state_.metrics().refuse(stream::Refusal::Forbidden);
    if (auth_.may_write != could_write || !auth_.may_write)
      log::info("ws", "viewer " + peer_ + " in room " + room_->name() +
                          (auth_.may_write ? ": auth accepted" : ": auth refused"));
    queue_text(std::move(auth_.reply));
    auth_.reply.clear();
  }
  if (err) send_error(err->message, err->path);
}

void WebsocketSession::apply_view(stream::ViewMode mode) {
  const bool browser = mode != stream::ViewMode::Server;
  view_.store(mode, std::memory_order_relaxed);
  outbox_.drop(browser ? Lane::Frame : Lane::State);  // what waits of the kind no longer wanted
  queue_text(protocol::wire_text(protocol::ViewReply{
      browser ? "browser" : "server", !browser                                ? "jpeg"
                                      : mode == stream::ViewMode::BrowserJson ? "json"
                                                                              : "binary"}));
  log::debug("ws", "viewer " + peer_ + " in room " + room_->name() + " renders in the " +
                       (browser ? "browser" : "server"));
  room_->redraw();  // one frame (or frame state) of the new kind now, even when paused
}

// Every message costs a token, whatever its type: junk floods the server as well as patches.
// At most one error a second tells the client that it is over the limit.
bool WebsocketSession::admit_message() {
  const auto now = RateLimiter::Clock::now();
  if (limiter_.try_take(now)) return true;
  state_.metrics().refuse(stream::Refusal::RateLimited);
  if (now >= next_rate_notice_) {
    next_rate_notice_ = now + std::chrono::seconds(1);
    log::debug("ws", "viewer " + peer_ + " is over the message rate limit");
    send_error(rate_limit_message(state_.config().patch_rate, "messages") +
                   "; this one and the next until then are dropped",
               "", limiter_.retry_after(now));
  }
  return false;
}

void WebsocketSession::send_error(const std::string& message, const std::string& path,
                                  std::optional<std::chrono::milliseconds> retry_after) {
  std::optional<long long> retry_ms;
  if (retry_after) retry_ms = retry_after->count();
  queue_text(protocol::wire_text(protocol::ErrorMessage{message, path, retry_ms}));
}

void WebsocketSession::queue_text(std::string text) {
  start_writing(outbox_.put_control(std::move(text)));
}

void WebsocketSession::on_class_state(const stream::ClassState& held) {
  queue_text(protocol::wire_text(protocol::ClassMessage{held.locked, held.spotlight,
                                                        stream::render_choice_name(held.render)}));
}

void WebsocketSession::on_shader(stream::ShaderStatePtr state) {
  queue_text(shader_message(state_, *state));
}

void WebsocketSession::on_frame(stream::FramePtr frame) {
  if (view_mode() != stream::ViewMode::Server) return;
  const stream::FramePtr offered = frame;
  link_.offered(*offered, queue_picture(Lane::Frame, std::move(frame)));
}

void WebsocketSession::on_frame_state(stream::FrameStatePtr state) {
  if (view_mode() != stream::ViewMode::Server) queue_picture(Lane::State, std::move(state));
}

bool WebsocketSession::queue_picture(Lane lane, Message picture) {
  const auto put = outbox_.put(lane, std::move(picture));
  if (put.superseded) {
    state_.metrics().drop(stream::DropReason::Superseded);
    meter_.dropped();
  }
  start_writing(put);
  return put.superseded;
}

void WebsocketSession::on_params(stream::ParamsStatePtr s) {
  // Broadcasts of two changes may cross on their way here: never an older document after a newer.
  const std::uint64_t version = s->version;
  start_writing(outbox_.put_ranked(Lane::Params, std::move(s), version));
}

void WebsocketSession::start_writing(ViewerOutbox::Put put) {
  if (put.pump) asio::post(strand_, [self = shared_from_this()] { self->pump(); });
}

void WebsocketSession::pump() { write_next(outbox_.take()); }

void WebsocketSession::pump_within_cap() {
  after_cap(link_, cap_timer_, [self = shared_from_this()] { self->pump(); });
}

void WebsocketSession::write_next(Next next) {
  if (next.step == Step::Close && !finished_ && !close_sent_) do_close();
  if (next.step != Step::Write) return;
  sending_message_ = std::move(next.message);
  const stream::ViewMode mode = view_mode();
  if (const auto* text = std::get_if<std::string>(&sending_message_)) {
    sending_ = Sending::Text;
    return write(*text, true);
  }
  if (const auto* params = std::get_if<stream::ParamsStatePtr>(&sending_message_)) {
    sending_ = Sending::Text;
    return write((*params)->message, true);
  }
  // A frame or frame state put just as the viewer switched kinds is no longer wanted. A state
  // built before a switch to JSON has no JSON form: the next one will (the room draws again on
  // every switch).
  if (const auto* frame = std::get_if<stream::FramePtr>(&sending_message_)) {
    if (mode == stream::ViewMode::Server) {
      const stream::FramePtr tiered = link_.pick(*frame);  // its tier of the picture, chosen now
      sending_message_ = tiered;
      sending_ = Sending::Meta;
      link_.writing();
      return write(tiered->meta_json, true);
    }
  } else if (const auto& state = std::get<stream::FrameStatePtr>(sending_message_);
             mode != stream::ViewMode::Server) {
    const bool as_json = mode == stream::ViewMode::BrowserJson;
    if (!as_json || !state->json.empty()) {
      sending_ = Sending::State;
      return write(as_json ? state->json : state->binary, as_json);
    }
  }
  sending_message_.emplace<std::string>();
  pump();
}

// Most messages go out whole at once (ws::Stream::write_now): no asynchronous write, and the
// chain goes on here. The others end in on_write as ever.
void WebsocketSession::write(std::string_view data, bool text) {
  const auto later = [this]() -> ws::Stream::Transferred {
    return beast::bind_front_handler(&WebsocketSession::on_write, shared_from_this());
  };
  if (ws_.write_now(asio::buffer(data.data(), data.size()), text, later)) on_write({}, data.size());
}

void WebsocketSession::on_write(beast::error_code ec, std::size_t bytes) {
  if (ec) {
    if (ec != asio::error::operation_aborted && ec != websocket::error::closed)
      log::debug("ws", "write to " + peer_ + ": " + ec.message());
    sending_message_.emplace<std::string>();
    return finish();
  }
  if (sending_ == Sending::Meta) {
    sending_ = Sending::Jpeg;
    const auto& image = std::get<stream::FramePtr>(sending_message_)->image;
    ws_.write(asio::buffer(image), false,
              beast::bind_front_handler(&WebsocketSession::on_write, shared_from_this()));
    return;
  }
  if (sending_ == Sending::Jpeg) {
    const std::size_t size = std::get<stream::FramePtr>(sending_message_)->image.size();
    count_frame_sent(state_.metrics().frames_sent_ws, size);
    link_.sent(size);
    sending_message_.emplace<std::string>();
    return pump_within_cap();
  }
  if (sending_ == Sending::State) count_frame_sent(state_.metrics().frame_states_sent, bytes);
  sending_message_.emplace<std::string>();
  pump();
}

void WebsocketSession::count_frame_sent(std::atomic<std::uint64_t>& counter, std::size_t bytes) {
  counter.fetch_add(1, std::memory_order_relaxed);
  state_.metrics().bytes_sent.fetch_add(bytes, std::memory_order_relaxed);
  meter_.sent(bytes);
}

void WebsocketSession::start_stats() {
  stats_timer_.expires_after(std::chrono::seconds(1));
  stats_timer_.async_wait([self = shared_from_this()](beast::error_code ec) {
    if (ec || self->finished_) return;
    const auto rates = self->meter_.rates();
    const protocol::StatsMessage stats{rates.fps,
                                       std::llround(rates.bytes_per_second),
                                       self->room_->viewers(),
                                       self->room_->name(),
                                       self->room_->fps(),
                                       rates.frames,
                                       self->meter_.dropped_count()};
    self->start_writing(self->outbox_.put(Lane::Stats, protocol::wire_text(stats)));
    self->start_stats();
  });
}

void WebsocketSession::heartbeat() {
  if (finished_ || close_sent_) return;
  const auto tick = pings_.tick(std::chrono::steady_clock::now());
  if (tick.action == ws::PingTracker::Action::Close) return close_unresponsive();
  if (tick.action == ws::PingTracker::Action::Ping)
    ws_.ping(tick.payload,
             [self = shared_from_this()](beast::error_code) { self->pings_.ping_written(); });
  ping_timer_.expires_after(state_.config().ping_interval);
  ping_timer_.async_wait([self = shared_from_this()](beast::error_code ec) {
    if (!ec) self->heartbeat();
  });
}

void WebsocketSession::on_pong(std::string_view payload) {
  const auto rtt = pings_.pong(payload, std::chrono::steady_clock::now());
  if (!rtt) return;
  const double seconds = std::chrono::duration<double>(*rtt).count();
  rtt_seconds_.store(seconds, std::memory_order_relaxed);
  state_.metrics().viewer_rtt_seconds.observe(seconds);
}

// A close frame would wait behind the write in flight, which may never end (a socket nobody
// reads): the socket is closed at once, and the pending read and write end with errors.
void WebsocketSession::close_unresponsive() {
  state_.metrics().viewers_unresponsive.fetch_add(1, std::memory_order_relaxed);
  log::info("ws", "viewer " + peer_ + " in room " + room_->name() + " missed " +
                      std::to_string(ws::PingTracker::kMaxMissed) + " pongs in a row: closed");
  beast::error_code ignored;
  ws_.socket().shutdown(tcp::socket::shutdown_both, ignored);
  ws_.socket().close(ignored);
  finish();
}

std::optional<stream::ViewerReport> WebsocketSession::report() const {
  auto r = meter_.report(stream::ViewerKind::WebSocket);
  r.client = client_;
  r.mode = view_mode();
  if (r.mode == stream::ViewMode::Server) r.tier = std::string(stream::tier_name(link_.tier()));
  if (const double rtt = rtt_seconds_.load(std::memory_order_relaxed); rtt >= 0.0)
    r.rtt_seconds = rtt;
  return r;
}

void WebsocketSession::shutdown() {
  asio::post(strand_, [self = shared_from_this()] {
    // No write in flight (nor the handshake): the close frame goes now, else after that write.
    const bool idle = self->outbox_.close();
    self->stats_timer_.cancel();
    self->ping_timer_.cancel();
    if (idle && !self->finished_) self->do_close();
    if (!idle) lift_unsent_limit(self->ws_.socket().native_handle());
  });
}

void WebsocketSession::on_render_error(const std::string& message) { send_error(message, ""); }

void WebsocketSession::on_room_closed() {
  asio::post(strand_, [self = shared_from_this()] {
    self->close_reason_ = "room deleted";
    self->shutdown();
  });
}

void WebsocketSession::do_close() {
  close_sent_ = true;
  ws_.close(websocket::close_reason(websocket::close_code::going_away, close_reason_),
            [self = shared_from_this()](beast::error_code) {});
}

void WebsocketSession::finish() {
  if (finished_) return;
  finished_ = true;
  outbox_.close();
  stats_timer_.cancel();
  cap_timer_.cancel();
  ping_timer_.cancel();
  room_->unsubscribe(this);
  if (counted_)
    log::info("ws", "viewer " + peer_ + " left room " + room_->name() + " (sent " +
                        std::to_string(meter_.rates().frames) + " frames)");
}

}  // namespace litstream::net
