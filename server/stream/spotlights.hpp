// The teacher's spotlights: for a class (the room-name prefix, see class_of) or for the whole
// server (""), the room whose scene those rooms' viewers are shown. A class's own spotlight
// wins over the server's. Thread safe; Room::set_spotlight tells the viewers.
#pragma once

#include <map>
#include <mutex>
#include <optional>
#include <string>
#include <string_view>

namespace litstream::stream {

class Spotlights {
 public:
  using Map = std::map<std::string, std::string, std::less<>>;

  void set(std::string_view klass, std::string_view room);
  bool clear(std::string_view klass);      // false: there was none
  bool clear_room(std::string_view room);  // a deleted room ends every spotlight on it
  void restore(const std::map<std::string, std::string>& saved);

  // What a room's viewers are shown ("": their own room's scene).
  std::string for_room(std::string_view room) const;
  std::optional<std::string> of_class(std::string_view klass) const;
  std::map<std::string, std::string> all() const;

 private:
  mutable std::mutex mutex_;
  Map map_;
};

}  // namespace litstream::stream
