#include "net/teacher_session.hpp"

#include <nlohmann/json.hpp>

#include "log.hpp"
#include "net/client_message.hpp"
#include "net/responses.hpp"
#include "net/room_listing.hpp"
#include "net/viewer_list.hpp"
#include "protocol/messages.hpp"
#include "stream/room.hpp"
#include "stream/room_name.hpp"

namespace litstream::net {

namespace {
std::atomic<std::size_t> open_sessions{0};
}  // namespace

TeacherSession::TeacherSession(tcp::socket&& socket, ServerState& state, std::string klass,
                               std::string client)
    : ws_(std::move(socket)), strand_(ws_.get_executor()), state_(state), klass_(std::move(klass)),
      client_(std::move(client)), timer_(strand_) {}

TeacherSession::~TeacherSession() { state_.remove_session(this); }

void TeacherSession::run(Request req) {
  ws_.accept(req, state_.config().ws_message_limit, set_common_headers,
             beast::bind_front_handler(&TeacherSession::on_accept, shared_from_this()));
}

void TeacherSession::shutdown() {
  asio::post(strand_, [self = shared_from_this()] {
    if (self->finished_) return;
    self->timer_.cancel();
    self->ws_.close(websocket::close_code::going_away,
                    [self](beast::error_code) { self->finish(); });
  });
}

void TeacherSession::on_accept(beast::error_code ec) {
  if (ec) return finish();
  if (open_sessions.fetch_add(1) >= kMaxSessions) {
    open_sessions.fetch_sub(1);
    finished_ = true;
    log::warn("class", "refused a teacher page: " + std::to_string(kMaxSessions) + " are open");
    ws_.close(websocket::close_reason(websocket::close_code::try_again_later,
                                      "too many teacher pages open"),
              [self = shared_from_this()](beast::error_code) {});
    return;
  }
  counted_ = true;
  log::info("class", "teacher page from " + client_ + " opened" +
                         (klass_.empty() ? "" : " for class " + klass_));
  do_read();
  pump();  // the handshake's write is done: the chain passes on
}

void TeacherSession::do_read() {
  ws_.read(beast::bind_front_handler(&TeacherSession::on_read, shared_from_this()));
}

void TeacherSession::on_read(beast::error_code ec, std::size_t) {
  if (ec) return finish();
  handle_text(std::string(ws_.message()));
  do_read();
}

// Only {"type":"auth","token":...} is understood; anything else gets an error.
void TeacherSession::handle_text(const std::string& text) {
  std::string token;
  if (const auto err = parse_teacher_message(text, token))
    return queue_text(
        protocol::wire_text(protocol::ErrorMessage{err->message, err->path, std::nullopt}));
  if (feed_) return queue_text(protocol::wire_text(protocol::AuthReply{true, std::nullopt}));
  const auto check = state_.admin_access(token, client_);
  protocol::AuthReply reply{check.access == ServerState::Access::Ok, std::nullopt};
  if (check.access == ServerState::Access::Throttled)
    reply.retry_after_ms = check.retry_after.count();
  else if (!reply.ok) state_.metrics().refuse(stream::Refusal::Forbidden);
  queue_text(protocol::wire_text(reply));
  if (!reply.ok) return;
  std::weak_ptr<TeacherSession> weak = shared_from_this();
  auto take_snapshot = [&state = state_](std::shared_ptr<stream::Room> room,
                                         stream::SnapshotDone done) {
    return state.snapshot(std::move(room), std::nullopt, std::move(done));
  };
  feed_.emplace(take_snapshot, [weak, strand = strand_](stream::TileFeed::Tile tile) {
    asio::post(strand, [weak, tile = std::move(tile)]() mutable {
      if (const auto self = weak.lock()) self->on_tile(std::move(tile));
    });
  });
  tick();
}

void TeacherSession::tick() {
  if (finished_) return;
  std::vector<std::shared_ptr<stream::Room>> all, rooms;
  state_.list_rooms(all);
  for (auto& r : all)
    if (klass_.empty() || stream::class_of(r->name()) == klass_) rooms.push_back(std::move(r));
  feed_->poll(rooms);
  if (ticks_++ % kTileFps == 0) {
    auto listing = room_listing(state_, klass_);
    add_links(listing, rooms);  // each room's worst viewer, for the teacher only
    queue_text(protocol::wire_text(protocol::RoomsMessage{std::move(listing)}));
  }
  timer_.expires_after(std::chrono::milliseconds(1000 / kTileFps));
  timer_.async_wait([self = shared_from_this()](beast::error_code ec) {
    if (!ec) self->tick();
  });
}

void TeacherSession::on_tile(stream::TileFeed::Tile tile) {
  if (finished_) return;
  const std::string room = tile.room;
  if (outbox_.put(room, std::move(tile)).pump) pump();  // the newest picture of the room wins
}

void TeacherSession::queue_text(std::string text) {
  if (outbox_.put_control(std::move(text)).pump) pump();
}

void TeacherSession::pump() {
  auto next = outbox_.take();
  if (next.step != TeacherOutbox::Step::Write) return;
  if (auto* text = std::get_if<std::string>(&next.message)) {
    sending_text_ = std::move(*text);
    sending_jpeg_.reset();
  } else {
    auto& t = std::get<stream::TileFeed::Tile>(next.message);
    sending_text_ = protocol::wire_text(
        protocol::TileMessage{t.room, t.width, t.height, t.version, t.time, t.jpeg->size()});
    sending_jpeg_ = std::move(t.jpeg);
  }
  jpeg_next_ = sending_jpeg_ != nullptr;
  ws_.write(asio::buffer(sending_text_), true,
            beast::bind_front_handler(&TeacherSession::on_write, shared_from_this()));
}

void TeacherSession::on_write(beast::error_code ec, std::size_t bytes) {
  if (ec) return finish();
  if (std::exchange(jpeg_next_, false)) {
    ws_.write(asio::buffer(*sending_jpeg_), false,
              beast::bind_front_handler(&TeacherSession::on_write, shared_from_this()));
    return;
  }
  state_.metrics().bytes_sent.fetch_add(bytes, std::memory_order_relaxed);
  sending_jpeg_.reset();
  pump();
}

void TeacherSession::finish() {
  if (finished_) return;
  finished_ = true;
  if (counted_) open_sessions.fetch_sub(1);
  timer_.cancel();
  feed_.reset();
  outbox_.close();
  if (counted_) log::info("class", "teacher page from " + client_ + " closed");
}

}  // namespace litstream::net
