#include "stream/spotlights.hpp"

#include "stream/room_name.hpp"

namespace litstream::stream {

void Spotlights::set(std::string_view klass, std::string_view room) {
  std::lock_guard lock(mutex_);
  map_.insert_or_assign(std::string(klass), std::string(room));
}

bool Spotlights::clear(std::string_view klass) {
  std::lock_guard lock(mutex_);
  const auto it = map_.find(klass);
  if (it == map_.end()) return false;
  map_.erase(it);
  return true;
}

bool Spotlights::clear_room(std::string_view room) {
  std::lock_guard lock(mutex_);
  return std::erase_if(map_, [room](const auto& kv) { return kv.second == room; }) > 0;
}

void Spotlights::restore(const std::map<std::string, std::string>& saved) {
  std::lock_guard lock(mutex_);
  map_.clear();
  for (const auto& [klass, room] : saved)
    if ((klass.empty() || valid_class_name(klass)) && valid_room_name(room))
      map_.emplace(klass, room);
}

std::string Spotlights::for_room(std::string_view room) const {
  std::lock_guard lock(mutex_);
  const std::string_view klass = class_of(room);
  if (!klass.empty())
    if (const auto it = map_.find(klass); it != map_.end()) return it->second;
  if (const auto it = map_.find(std::string_view()); it != map_.end()) return it->second;
  return {};
}

std::optional<std::string> Spotlights::of_class(std::string_view klass) const {
  std::lock_guard lock(mutex_);
  const auto it = map_.find(klass);
  if (it == map_.end()) return std::nullopt;
  return it->second;
}

std::map<std::string, std::string> Spotlights::all() const {
  std::lock_guard lock(mutex_);
  return {map_.begin(), map_.end()};
}

}  // namespace litstream::stream
