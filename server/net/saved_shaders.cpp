#include "net/saved_shaders.hpp"

#include <nlohmann/json.hpp>

#include "log.hpp"
#include "net/server_state.hpp"
#include "net/shader_api.hpp"

namespace litstream::net {

namespace {

// Checks saved[next] and, once it is answered, the one after it.
void recheck_from(ServerState& state, std::shared_ptr<const std::vector<SavedShader>> saved,
                  std::size_t next) {
  if (next >= saved->size()) return;
  const SavedShader& item = (*saved)[next];
  auto room = state.find_room(item.room);
  if (!room) return recheck_from(state, saved, next + 1);
  const protocol::ShaderRequest request{item.sources.lighting, item.sources.deform};
  change_shader(state, room, request,
                [&state, saved, next, room](http::status status, const nlohmann::json& body) {
                  if (status == http::status::ok) {
                    log::info("shader", "room " + room->name() +
                                            ": its saved shader passed the checks again");
                  } else {
                    const std::string why = "its saved shader did not pass the checks at start (" +
                                            body.value("error", std::string("refused")) +
                                            "): the room draws with the lecture's shader";
                    log::warn("shader", "room " + room->name() + ": " + why);
                    room->fall_back(why);
                  }
                  recheck_from(state, saved, next + 1);
                });
}

}  // namespace

void recheck_saved_shaders(ServerState& state, std::vector<SavedShader> saved) {
  if (saved.empty()) return;
  log::info("shader", std::to_string(saved.size()) +
                          " saved room shader(s) to check again; those rooms draw with the "
                          "lecture's shader until theirs has passed");
  recheck_from(state, std::make_shared<const std::vector<SavedShader>>(std::move(saved)), 0);
}

}  // namespace litstream::net
