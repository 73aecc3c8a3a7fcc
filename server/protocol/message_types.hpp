// The protocol's message types, both ways, taken from their definitions (messages.hpp,
// client_messages.hpp): what the page's own list (web_client/js/messages.js) is checked
// against (tests/unit/protocol_types.cpp prints these for that test), and what the server's
// dispatch of client messages must handle (net/client_message.cpp).
#pragma once

#include <array>
#include <string_view>

#include "protocol/client_messages.hpp"
#include "protocol/messages.hpp"

namespace litstream::protocol {

template <typename... Messages>
inline constexpr std::array<std::string_view, sizeof...(Messages)> kTypesOf{Messages::kType...};

// What the server sends, to a viewer (/ws) or the teacher's grid (/api/class/ws).
inline constexpr auto kServerMessageTypes =
    kTypesOf<FrameMessage, ParamsMessage, ShaderMessage, StatsMessage, ErrorMessage, AuthReply,
             ClassMessage, StateMessage, ViewReply, RoomsMessage, TileMessage>;

// What the server reads from a client.
inline constexpr auto kClientMessageTypes =
    kTypesOf<ParamsRequest, AuthRequest, ViewRequest, ShaderRequest>;

}  // namespace litstream::protocol
