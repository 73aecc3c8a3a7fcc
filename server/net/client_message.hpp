// What a WebSocket client's text message does, without a socket: reads its "type", parses it
// with the protocol's parse function of that type (protocol/client_messages.hpp) and applies
// {"type":"params","patch":{...}} to the room, {"type":"auth",...} and {"type":"view",...} to
// the connection, {"type":"shader",...} to the connection to start (it is checked and built
// later, net/shader_api.hpp), or says what is wrong.
// WebsocketSession calls it for every text message; the fuzzer calls it directly.
#pragma once

#include <chrono>
#include <functional>
#include <optional>
#include <string>
#include <string_view>

#include "params/param_table.hpp"
#include "protocol/client_messages.hpp"
#include "stream/subscriber.hpp"

namespace litstream::stream {
class Room;
}

namespace litstream::net {

// What is wrong with a message; `path`: its JSON pointer, "" for the whole message.
using ClientMessageError = protocol::MessageError;

// The connection's write permission for a protected room: {"type":"auth","token":...} asks
// `check` and sets `may_write` (and `admin`: the admin's token, which writes locked rooms
// too); `reply` gets the {"type":"auth","ok":...} answer to send. A check refused because
// the address tried too many wrong tokens sets `retry_after`.
struct ClientAuth {
  struct Verdict {
    bool ok = false;
    bool admin = false;
    std::optional<std::chrono::milliseconds> retry_after;
  };
  std::function<Verdict(std::string_view token)> check;
  bool may_write = false;
  bool admin = false;
  std::optional<std::chrono::milliseconds> retry_after;
  std::string reply;
};

// {"type":"view","render":...,"format":...} asks for JPEG frames or frame states
// (docs/browser-rendering.md): `requested` gets the mode, for the connection to apply.
struct ClientView {
  std::optional<stream::ViewMode> requested;
  std::optional<double> max_kbps;  // with ViewMode::Server: the viewer's cap (none: no cap)
  bool pin_full = false;           // with ViewMode::Server: always the full tier
};

// {"type":"shader",...} asks for the room's own shader: `requested` gets it once the room may
// be changed on this connection, for the connection to check and apply.
struct ClientShader {
  std::optional<protocol::ShaderRequest> requested;
};

// Applies the message; nullopt when it was understood and applied, else the error to send back.
// Never throws; the room changes only when the whole message is valid. A protected room's
// parameters change only after an accepted auth message (never without `auth`). A view
// message needs `view` (else it is refused).
std::optional<ClientMessageError> handle_client_text(const params::ParamTable& table,
                                                     stream::Room& room, std::string_view text,
                                                     ClientAuth* auth = nullptr,
                                                     ClientView* view = nullptr,
                                                     ClientShader* shader = nullptr);

// The teacher's grid (/api/class/ws) understands one message, {"type":"auth","token":"..."}:
// nullopt with `token` set, else the error to send back. Never throws.
std::optional<ClientMessageError> parse_teacher_message(std::string_view text, std::string& token);

}  // namespace litstream::net
