#include "stream/room_name.hpp"

namespace litstream::stream {

bool valid_room_name(std::string_view name) {
  if (name.empty() || name.size() > 32) return false;
  for (const char c : name)
    if (!((c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '-')) return false;
  return true;
}

std::string_view class_of(std::string_view room) {
  const auto dash = room.rfind('-');
  if (dash == std::string_view::npos || dash == 0 || dash + 1 == room.size()) return {};
  for (const char c : room.substr(dash + 1))
    if (c < '0' || c > '9') return {};
  return room.substr(0, dash);
}

bool valid_class_name(std::string_view name) {
  return name.size() <= kMaxClassName && valid_room_name(name);
}

}  // namespace litstream::stream
