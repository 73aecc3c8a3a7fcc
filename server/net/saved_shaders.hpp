// Rooms' saved shaders are checked again at start, as a new one is (check, probe, build):
// the lecture's files, the driver or the GPU may have changed since a shader was applied, and
// a shader that now hangs or fails would otherwise be drawn unchecked. Until its check is
// done a restored room draws with the lecture's shader; then it gets its own back (the
// shader's version goes up by one, its viewers are told), or stays on the lecture's with a
// `fallback` saying why. One check for the rooms that saved the same files (a class push),
// one after another in the checker's single worker.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "shader/scene_shader.hpp"

namespace litstream::net {

class ServerState;

struct SavedShader {
  std::string room;
  shader::SceneShader sources;  // the room's own files, as saved
};

// Starts the checks (returns at once); `state` must outlive them (its ShaderJobs end first).
void recheck_saved_shaders(ServerState& state, std::vector<SavedShader> saved);

}  // namespace litstream::net
