// Every room by name. "default" always exists; other valid names ([a-z0-9-]{1,32}) are created
// explicitly (create) or, when auto_create is on, on first use, up to a limit. Shares the
// total frame budget fairly among watched rooms. Thread safe.
#pragma once

#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "stream/room.hpp"
#include "stream/room_name.hpp"

namespace litstream::stream {

struct RegistryOptions {
  bool auto_create = true;          // false: an unknown room is NotFound
  double frame_budget = 0.0;        // frames per second, all rooms together; 0: none
  std::function<void()> on_change;  // a room was created, deleted or changed its parameters
  // The spotlight a new room starts with (Spotlights::for_room); none when unset.
  std::function<std::string(std::string_view room)> spotlight_for;
  // The render setting a new room starts with (ClassRenders::for_room); "server" when unset.
  std::function<RenderChoice(std::string_view room)> render_for;
};

class RoomRegistry {
 public:
  enum class Status { Ok, BadName, Full, Exists, NotFound, IsDefault };
  struct Lookup {
    std::shared_ptr<Room> room;  // null unless status == Ok
    Status status = Status::Ok;
  };

  RoomRegistry(const params::ParamTable& table, Metrics& metrics, std::size_t max_rooms,
               Room::Wake wake, RegistryOptions options = {});

  // The room; created when it does not exist yet, auto_create is on and there is space.
  Lookup get_or_create(std::string_view name);
  // A new room (Exists, Full or BadName otherwise).
  Lookup create(std::string_view name, std::optional<TokenHash> token);
  // Several new rooms, all or none (a class): Exists (the first such name in `conflict`),
  // Full (they would not all fit) or BadName otherwise.
  struct NewRoom {
    std::string name;
    std::optional<TokenHash> token;
  };
  Status create_all(const std::vector<NewRoom>& rooms, std::string* conflict = nullptr);
  // Deletes a room and tells its viewers; "default" cannot be deleted (IsDefault).
  Status remove(std::string_view name);
  // A saved room at start (any limit notwithstanding; "default" gets its saved parameters).
  void restore(const std::string& name, const params::Params& params, RoomInit init);
  std::shared_ptr<Room> find(std::string_view name) const;
  std::shared_ptr<Room> default_room() const;
  // Every room, in name order; `out` is reused.
  void list(std::vector<std::shared_ptr<Room>>& out) const;
  std::size_t max_rooms() const { return max_rooms_; }
  bool auto_create() const { return options_.auto_create; }
  double frame_budget() const { return options_.frame_budget; }

 private:
  std::shared_ptr<Room> make_room(std::string name, const params::Params& p, RoomInit init);
  void on_room_event();  // a room's schedule changed: share the budget again, wake the renderer
  void rebalance();

  const params::ParamTable& table_;
  Metrics& metrics_;
  const std::size_t max_rooms_;
  const Room::Wake wake_;
  const RegistryOptions options_;
  mutable std::mutex mutex_;
  std::map<std::string, std::shared_ptr<Room>, std::less<>> rooms_;
  std::shared_ptr<Room> default_;
  std::mutex balance_mutex_;
};

}  // namespace litstream::stream
