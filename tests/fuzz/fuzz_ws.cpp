// libFuzzer target: a WebSocket client's text message -> handle_client_text (the code every
// WebsocketSession runs for a text message), against a real Room, and parse_teacher_message
// (what the teacher's grid reads). Checked: it never throws or crashes, a refused message
// leaves the room's state (version, JSON) unchanged, an accepted view message changes only
// the connection, an accepted patch bumps the version, and the teacher's parse either gives a
// token or says why not.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "net/client_message.hpp"
#include "stream/metrics.hpp"
#include "stream/room.hpp"

using namespace litstream;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const params::ParamTable table(params::TableOptions{{"checker", "white", "kobe"}});
  static stream::Metrics metrics;
  static stream::Room room("default", table, metrics, [] {});
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  const auto before = room.state();
  net::ClientView view;
  const auto err = net::handle_client_text(table, room, text, nullptr, &view);
  const auto after = room.state();
  if (err) {
    if (after != before || err->message.empty() || view.requested) __builtin_trap();
  } else if (view.requested) {
    if (after != before) __builtin_trap();
  } else if (after->version != before->version + 1) {
    __builtin_trap();
  }
  std::string token;
  const auto teacher = net::parse_teacher_message(text, token);
  if (teacher && teacher->message.empty()) __builtin_trap();
  return 0;
}
