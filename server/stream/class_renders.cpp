#include "stream/class_renders.hpp"

#include "stream/room_name.hpp"

namespace litstream::stream {

void ClassRenders::set(std::string_view klass, RenderChoice choice) {
  std::lock_guard lock(mutex_);
  map_.insert_or_assign(std::string(klass), choice);
}

void ClassRenders::restore(const std::map<std::string, std::string>& saved) {
  std::lock_guard lock(mutex_);
  map_.clear();
  for (const auto& [klass, name] : saved)
    if (const auto choice = parse_render_choice(name);
        choice && (klass.empty() || valid_class_name(klass)))
      map_.emplace(klass, *choice);
}

RenderChoice ClassRenders::for_class(std::string_view klass) const {
  std::lock_guard lock(mutex_);
  if (const auto it = map_.find(klass); it != map_.end()) return it->second;
  if (const auto it = map_.find(std::string_view()); it != map_.end()) return it->second;
  return default_;
}

RenderChoice ClassRenders::for_room(std::string_view room) const {
  return for_class(class_of(room));
}

std::map<std::string, std::string> ClassRenders::all() const {
  std::lock_guard lock(mutex_);
  std::map<std::string, std::string> out;
  for (const auto& [klass, choice] : map_) out.emplace(klass, render_choice_name(choice));
  return out;
}

}  // namespace litstream::stream
