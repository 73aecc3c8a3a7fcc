// GET /api/class/load (docs/classroom.md): what the server's drawing costs, for the teacher's
// load panel: the cores the process keeps busy, and each room of the class with its rendered
// fps against its target, so the page can say when the server cannot keep up.
#pragma once

#include <nlohmann/json.hpp>
#include <string>

#include "net/server_state.hpp"

namespace litstream::net {

// A room is behind when it plays, is watched, and renders fewer than its stream.fps less this
// much: max(1 frame, 10 %).
bool behind_target(double fps, double target);

// {"cores_busy","cores","window_s","render","rooms_watched","rooms_drawing","rooms_behind",
//  "keeping_up","rooms":[{"name","viewers","server_viewers","fps","target_fps","behind"}]}
// for the rooms of class `klass` ("" : every room). The cores are the whole process's.
nlohmann::json server_load(ServerState& state, const std::string& klass);

}  // namespace litstream::net
