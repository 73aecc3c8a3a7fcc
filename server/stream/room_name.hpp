// What a room may be called, and the one room that always exists.
#pragma once

#include <cstddef>
#include <string_view>

namespace litstream::stream {

// The room every bare path addresses; it always exists and cannot be deleted.
inline constexpr std::string_view kDefaultRoom = "default";
// What a valid room name is, as said to clients; valid_room_name checks it.
inline constexpr std::string_view kRoomNameRule = "1 to 32 characters of a-z, 0-9 and '-'";
bool valid_room_name(std::string_view name);

// The class a room belongs to: its name up to the last "-NN" (digits), as the class rooms are
// made (POST /api/class/rooms): "physics-07" → "physics". "" for a room of no class.
std::string_view class_of(std::string_view room);
// A class name is a room name that leaves room for "-NN" (at most 29 characters).
inline constexpr std::size_t kMaxClassName = 29;
bool valid_class_name(std::string_view name);

}  // namespace litstream::stream
