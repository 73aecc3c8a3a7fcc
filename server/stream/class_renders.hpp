// The teacher's render setting per class (the room-name prefix, see class_of) or for the whole
// server (""). A room follows its class's own setting, else the server's, else the default
// (--default-render). Thread safe; ServerState tells the rooms (Room::set_render).
#pragma once

#include <map>
#include <mutex>
#include <optional>
#include <string>
#include <string_view>

#include "stream/render_choice.hpp"

namespace litstream::stream {

class ClassRenders {
 public:
  explicit ClassRenders(RenderChoice fallback = RenderChoice::Server) : default_(fallback) {}

  void set(std::string_view klass, RenderChoice choice);
  // Saved settings (class → "server"|"browser"|"auto"); bad names and values are skipped.
  void restore(const std::map<std::string, std::string>& saved);

  // What a room's viewers are told.
  RenderChoice for_room(std::string_view room) const;
  // What the rooms of `klass` ("" : the whole server) follow when they have no class of
  // their own: its own setting, else the server's, else the default.
  RenderChoice for_class(std::string_view klass) const;
  std::map<std::string, std::string> all() const;  // to save

 private:
  mutable std::mutex mutex_;  // guards map_
  std::map<std::string, RenderChoice, std::less<>> map_;
  const RenderChoice default_;
};

}  // namespace litstream::stream
