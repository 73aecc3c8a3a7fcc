#include "stream/room_registry.hpp"

#include <algorithm>

#include "stream/metrics.hpp"

namespace litstream::stream {

RoomRegistry::RoomRegistry(const params::ParamTable& table, Metrics& metrics, std::size_t max_rooms,
                           Room::Wake wake, RegistryOptions options)
    : table_(table), metrics_(metrics), max_rooms_(std::max<std::size_t>(1, max_rooms)),
      wake_(std::move(wake)), options_(std::move(options)) {
  default_ = make_room(std::string(kDefaultRoom), {}, {});
  rooms_.emplace(kDefaultRoom, default_);
  metrics_.rooms.store(1);
  metrics_.frame_budget.store(static_cast<std::int64_t>(options_.frame_budget));
}

std::shared_ptr<Room> RoomRegistry::make_room(std::string name, const params::Params& p,
                                              RoomInit init) {
  init.on_change = options_.on_change;
  if (options_.spotlight_for) init.spotlight = options_.spotlight_for(name);
  if (options_.render_for) init.render = options_.render_for(name);
  return std::make_shared<Room>(
      std::move(name), table_, metrics_, [this] { on_room_event(); }, p, std::move(init));
}

RoomRegistry::Lookup RoomRegistry::get_or_create(std::string_view name) {
  if (!valid_room_name(name)) return {nullptr, Status::BadName};
  {
    std::lock_guard lock(mutex_);
    if (auto it = rooms_.find(name); it != rooms_.end()) return {it->second, Status::Ok};
  }
  if (!options_.auto_create) return {nullptr, Status::NotFound};
  auto found = create(name, std::nullopt);
  if (found.status == Status::Exists) return {find(name), Status::Ok};  // a race: it is there now
  return found;
}

RoomRegistry::Lookup RoomRegistry::create(std::string_view name, std::optional<TokenHash> token) {
  if (!valid_room_name(name)) return {nullptr, Status::BadName};
  std::shared_ptr<Room> room;
  {
    std::lock_guard lock(mutex_);
    if (rooms_.contains(name)) return {nullptr, Status::Exists};
    if (rooms_.size() >= max_rooms_) {
      metrics_.refuse(Refusal::MaxRooms);
      return {nullptr, Status::Full};
    }
    RoomInit init;
    init.token = std::move(token);
    room = make_room(std::string(name), {}, std::move(init));
    rooms_.emplace(std::string(name), room);
    metrics_.rooms.store(static_cast<std::int64_t>(rooms_.size()));
  }
  if (options_.on_change) options_.on_change();
  return {room, Status::Ok};
}

RoomRegistry::Status RoomRegistry::create_all(const std::vector<NewRoom>& rooms,
                                              std::string* conflict) {
  for (const auto& r : rooms)
    if (!valid_room_name(r.name)) return Status::BadName;
  {
    std::lock_guard lock(mutex_);
    for (const auto& r : rooms) {
      if (!rooms_.contains(r.name)) continue;
      if (conflict) *conflict = r.name;
      return Status::Exists;
    }
    if (rooms_.size() + rooms.size() > max_rooms_) {
      metrics_.refuse(Refusal::MaxRooms);
      return Status::Full;
    }
    for (const auto& r : rooms) {
      RoomInit init;
      init.token = r.token;
      rooms_.emplace(r.name, make_room(r.name, {}, std::move(init)));
    }
    metrics_.rooms.store(static_cast<std::int64_t>(rooms_.size()));
  }
  if (options_.on_change) options_.on_change();
  return Status::Ok;
}

RoomRegistry::Status RoomRegistry::remove(std::string_view name) {
  if (!valid_room_name(name)) return Status::BadName;
  if (name == kDefaultRoom) return Status::IsDefault;
  std::shared_ptr<Room> room;
  {
    std::lock_guard lock(mutex_);
    const auto it = rooms_.find(name);
    if (it == rooms_.end()) return Status::NotFound;
    room = std::move(it->second);
    rooms_.erase(it);
    metrics_.rooms.store(static_cast<std::int64_t>(rooms_.size()));
  }
  room->close();
  if (options_.on_change) options_.on_change();
  return Status::Ok;
}

void RoomRegistry::restore(const std::string& name, const params::Params& params, RoomInit init) {
  if (!valid_room_name(name)) return;
  auto room = make_room(name, params, std::move(init));
  std::lock_guard lock(mutex_);
  if (name == kDefaultRoom) default_ = room;
  rooms_[name] = std::move(room);
  metrics_.rooms.store(static_cast<std::int64_t>(rooms_.size()));
}

std::shared_ptr<Room> RoomRegistry::find(std::string_view name) const {
  std::lock_guard lock(mutex_);
  const auto it = rooms_.find(name);
  return it == rooms_.end() ? nullptr : it->second;
}

std::shared_ptr<Room> RoomRegistry::default_room() const {
  std::lock_guard lock(mutex_);
  return default_;
}

void RoomRegistry::list(std::vector<std::shared_ptr<Room>>& out) const {
  out.clear();
  std::lock_guard lock(mutex_);
  for (const auto& [name, room] : rooms_) out.push_back(room);
}

void RoomRegistry::on_room_event() {
  if (options_.frame_budget > 0.0) rebalance();
  if (wake_) wake_();
}

// Max-min fair share (water filling): rooms asking for less than an equal share get what they
// ask; what they leave is split equally among the others, which are capped at that share.
void RoomRegistry::rebalance() {
  std::lock_guard balance(balance_mutex_);
  std::vector<std::shared_ptr<Room>> rooms;
  list(rooms);
  std::vector<std::pair<double, Room*>> demand;
  for (const auto& r : rooms)
    if (const double d = r->demand_fps(); d > 0.0) demand.emplace_back(d, r.get());
  std::sort(demand.begin(), demand.end(),
            [](const auto& a, const auto& b) { return a.first < b.first; });
  double left = options_.frame_budget;
  std::int64_t throttled = 0;
  std::size_t i = 0;
  for (; i < demand.size(); ++i) {
    const double share = left / static_cast<double>(demand.size() - i);
    if (demand[i].first > share) break;
    left -= demand[i].first;
    demand[i].second->set_fps_cap(0.0);
  }
  const double share = i < demand.size() ? left / static_cast<double>(demand.size() - i) : 0.0;
  for (; i < demand.size(); ++i, ++throttled) demand[i].second->set_fps_cap(share);
  metrics_.rooms_throttled.store(throttled);
}

}  // namespace litstream::stream
