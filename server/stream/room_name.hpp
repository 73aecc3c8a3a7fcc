// What a room may be called, and the one room that always exists.
#pragma once

#include <string_view>

namespace litstream::stream {

// The room every bare path addresses; it always exists and cannot be deleted.
inline constexpr std::string_view kDefaultRoom = "default";
// What a valid room name is, as said to clients; valid_room_name checks it.
inline constexpr std::string_view kRoomNameRule = "1 to 32 characters of a-z, 0-9 and '-'";
bool valid_room_name(std::string_view name);

}  // namespace litstream::stream
