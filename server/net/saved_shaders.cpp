#include "net/saved_shaders.hpp"

#include <algorithm>
#include <nlohmann/json.hpp>

#include "log.hpp"
#include "net/server_state.hpp"
#include "net/shader_api.hpp"

namespace litstream::net {

namespace {

// Rooms that saved the same files (a class push): one check for all of them.
struct SavedGroup {
  shader::SceneShader sources;
  std::vector<std::string> rooms;
};
using Groups = std::shared_ptr<const std::vector<SavedGroup>>;

std::vector<SavedGroup> grouped(std::vector<SavedShader> saved) {
  std::vector<SavedGroup> groups;
  for (auto& s : saved) {
    auto same = std::find_if(groups.begin(), groups.end(),
                             [&](const SavedGroup& g) { return g.sources == s.sources; });
    if (same == groups.end()) same = groups.insert(groups.end(), {std::move(s.sources), {}});
    same->rooms.push_back(std::move(s.room));
  }
  return groups;
}

void fall_back_all(const std::vector<std::shared_ptr<stream::Room>>& rooms,
                   const std::string& error) {
  const std::string why = "its saved shader did not pass the checks at start (" + error +
                          "): the room draws with the lecture's shader";
  for (const auto& room : rooms) {
    log::warn("shader", "room " + room->name() + ": " + why);
    room->fall_back(why);
  }
}

// Checks (*groups)[next] and, once it is answered, the one after it.
void recheck_from(ServerState& state, Groups groups, std::size_t next) {
  if (next >= groups->size()) return;
  const SavedGroup& group = (*groups)[next];
  std::vector<std::shared_ptr<stream::Room>> rooms;
  for (const auto& name : group.rooms)
    if (auto room = state.find_room(name)) rooms.push_back(std::move(room));
  if (rooms.empty()) return recheck_from(state, groups, next + 1);
  if (const auto why = shaders_unavailable(state)) {
    fall_back_all(rooms, *why);
    return recheck_from(state, groups, next + 1);
  }
  const protocol::ShaderRequest request{group.sources.lighting, group.sources.deform};
  const std::string who =
      "the saved shader of room " + rooms.front()->name() +
      (rooms.size() > 1 ? " and " + std::to_string(rooms.size() - 1) + " more" : std::string());
  try_shader_set(
      state, who, rooms.front(), group.sources, shader_set(state, group.sources, request),
      [&state, groups, next, rooms](http::status, const nlohmann::json& body) {
        fall_back_all(rooms, first_error(body));
        recheck_from(state, groups, next + 1);
      },
      [&state, groups, next, rooms] {
        for (const auto& room : rooms) {
          room->set_shader((*groups)[next].sources);
          log::info("shader",
                    "room " + room->name() + ": its saved shader passed the checks again");
        }
        recheck_from(state, groups, next + 1);
      });
}

}  // namespace

void recheck_saved_shaders(ServerState& state, std::vector<SavedShader> saved) {
  if (saved.empty()) return;
  log::info("shader", std::to_string(saved.size()) +
                          " saved room shader(s) to check again; those rooms draw with the "
                          "lecture's shader until theirs has passed");
  recheck_from(state, std::make_shared<const std::vector<SavedGroup>>(grouped(std::move(saved))),
               0);
}

}  // namespace litstream::net
