#include "net/server_load.hpp"

#include <algorithm>
#include <cmath>
#include <thread>
#include <vector>

#include "stream/room.hpp"
#include "stream/room_name.hpp"

namespace litstream::net {

using nlohmann::json;

namespace {

double tenths(double v) { return std::round(v * 10.0) / 10.0; }

}  // namespace

bool behind_target(double fps, double target) {
  return target > 0.0 && fps < target - std::max(1.0, 0.1 * target);
}

json server_load(ServerState& state, const std::string& klass) {
  std::vector<std::shared_ptr<stream::Room>> all;
  state.list_rooms(all);
  json rooms = json::array();
  int watched = 0, drawing = 0, behind = 0;
  for (const auto& r : all) {
    if (!klass.empty() && stream::class_of(r->name()) != klass) continue;
    const std::size_t viewers = r->viewers();
    const std::size_t server_viewers = r->server_viewers();
    const auto& p = r->state()->params;
    // Still scenes are not redrawn: only a playing, watched room has a frame rate to keep.
    const double target = viewers > 0 && p.animation.playing ? p.stream.fps : 0.0;
    const double fps = r->fps();
    const bool late = behind_target(fps, target);
    watched += viewers > 0;
    drawing += server_viewers > 0;
    behind += late;
    rooms.push_back({{"name", r->name()},
                     {"viewers", viewers},
                     {"server_viewers", server_viewers},
                     {"fps", tenths(fps)},
                     {"target_fps", target},
                     {"behind", late}});
  }
  const auto cpu = state.cpu_busy();
  return {{"cores_busy", std::round(cpu.cores_busy * 100.0) / 100.0},
          {"cores", std::max(1u, std::thread::hardware_concurrency())},
          {"window_s", tenths(cpu.window_s)},
          {"render", stream::render_choice_name(state.render_of(klass))},
          {"rooms_watched", watched},
          {"rooms_drawing", drawing},
          {"rooms_behind", behind},
          {"keeping_up", behind == 0},
          {"rooms", rooms}};
}

}  // namespace litstream::net
