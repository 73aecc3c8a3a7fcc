// The teacher's grid over one WebSocket, /api/class/ws[?class=NAME] (docs/classroom.md): after
// {"type":"auth","token":<admin token>} is accepted, a "rooms" message (the listing of GET
// /api/rooms) once a second, and a small picture of each room of the class whenever it changed
// ("tile", then the JPEG as a binary message), from stream::TileFeed at up to kTileFps. The
// outbox (net/outbox.hpp) holds a few text messages and one picture per room (the newest wins,
// the rooms in turns), so a slow page costs no more than that. Everything runs on the session's
// strand.
#pragma once

#include <boost/asio/steady_timer.hpp>
#include <memory>
#include <optional>
#include <string>
#include <variant>

#include "net/http_types.hpp"
#include "net/outbox.hpp"
#include "net/server_state.hpp"
#include "stream/tile_feed.hpp"
#include "ws/stream.hpp"

namespace litstream::net {

class TeacherSession : public std::enable_shared_from_this<TeacherSession>, public Closable {
 public:
  static constexpr int kTileFps = 3;
  static constexpr std::size_t kMaxSessions = 8;  // teacher pages open at once

  // `client`: the address resolved from the upgrade request (net/request_client.hpp).
  TeacherSession(tcp::socket&& socket, ServerState& state, std::string klass, std::string client);
  ~TeacherSession() override;
  void run(Request req);
  void shutdown() override;

 private:
  // A text message, or a room's picture (a "tile" message, then its JPEG); keyed by room.
  using Message = std::variant<std::string, stream::TileFeed::Tile>;
  using TeacherOutbox = Outbox<Message, std::string>;

  void on_accept(beast::error_code ec);
  void do_read();
  void on_read(beast::error_code ec, std::size_t bytes);
  void handle_text(const std::string& text);
  void tick();  // strand: the pictures due, and the listing once a second
  void on_tile(stream::TileFeed::Tile tile);  // strand
  void queue_text(std::string text);          // strand
  void pump();                                // strand, the chain held: the next write
  void on_write(beast::error_code ec, std::size_t bytes);
  void finish();

  ws::Stream ws_;
  asio::any_io_executor strand_;
  ServerState& state_;
  const std::string klass_;   // "" : every room of the server
  const std::string client_;  // after a trusted proxy's header: the auth throttle, the log
  asio::steady_timer timer_;
  std::optional<stream::TileFeed> feed_;  // made once the admin token was accepted
  int ticks_ = 0;

  static constexpr std::size_t kMaxTexts = 8;
  // Text first, then one picture per room in turn; the handshake's write holds its chain at first.
  TeacherOutbox outbox_{kMaxTexts, OutboxOrder::Turns};
  std::string sending_text_;                                       // the write in flight
  std::shared_ptr<const std::vector<std::uint8_t>> sending_jpeg_;  // a tile's, after its text
  bool jpeg_next_ = false;  // the text in flight is a tile's: its JPEG follows
  bool finished_ = false;
  bool counted_ = false;  // in open_sessions
};

}  // namespace litstream::net
