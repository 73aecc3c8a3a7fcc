// The teacher's grid over one WebSocket, /api/class/ws[?class=NAME] (docs/classroom.md): after
// {"type":"auth","token":<admin token>} is accepted, a "rooms" message (the listing of GET
// /api/rooms) once a second, and a small picture of each room of the class whenever it changed
// ("tile", then the JPEG as a binary message), from stream::TileFeed at up to kTileFps. The
// outbox holds at most the latest listing and one picture per room (the newest wins), so a slow
// page costs no more than that. Everything runs on the session's strand.
#pragma once

#include <boost/asio/steady_timer.hpp>
#include <deque>
#include <map>
#include <memory>
#include <optional>
#include <string>

#include "net/http_types.hpp"
#include "net/server_state.hpp"
#include "stream/tile_feed.hpp"
#include "ws/stream.hpp"

namespace litstream::net {

class TeacherSession : public std::enable_shared_from_this<TeacherSession>, public Closable {
 public:
  static constexpr int kTileFps = 3;
  static constexpr std::size_t kMaxSessions = 8;  // teacher pages open at once

  TeacherSession(tcp::socket&& socket, ServerState& state, std::string klass);
  ~TeacherSession() override;
  void run(Request req);
  void shutdown() override;

 private:
  struct Outgoing {
    std::string text;
    std::shared_ptr<const std::vector<std::uint8_t>> binary;  // after the text, when set
  };

  void on_accept(beast::error_code ec);
  void do_read();
  void on_read(beast::error_code ec, std::size_t bytes);
  void handle_text(const std::string& text);
  void tick();  // strand: the pictures due, and the listing once a second
  void on_tile(stream::TileFeed::Tile tile);  // strand
  void queue_text(std::string text);          // strand
  void pump();                                // strand: the next write
  void on_write(beast::error_code ec, std::size_t bytes);
  void finish();

  ws::Stream ws_;
  asio::any_io_executor strand_;
  ServerState& state_;
  const std::string klass_;  // "" : every room of the server
  std::string client_;
  asio::steady_timer timer_;
  std::optional<stream::TileFeed> feed_;  // made once the admin token was accepted
  int ticks_ = 0;

  // The outbox (strand only): text first, then one picture per room in turn.
  std::deque<std::string> texts_;
  std::map<std::string, stream::TileFeed::Tile> tiles_;
  std::string next_tile_room_;  // round robin over tiles_
  std::optional<Outgoing> sending_;
  bool sending_binary_ = false;
  bool writing_ = false;
  bool finished_ = false;
  bool counted_ = false;  // in open_sessions
};

}  // namespace litstream::net
