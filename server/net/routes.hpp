// Which resource a request target names: the API paths of the interface contract (docs/api.md),
// their room variants, or a static file. Pure string work, no Beast.
#pragma once

#include <optional>
#include <string>
#include <string_view>

#include "stream/room_name.hpp"

namespace litstream::net {

enum class Resource {
  Healthz,
  Metrics,
  Schema,
  Params,
  Frame,
  FramePng,
  SceneGlb,
  SavedPage,  // /api/page.html, /api/rooms/{room}/page.html: the room as one offline HTML file
  Mjpeg,
  WebSocket,
  RoomList,
  Static,
  NotFound,
  BadRoom,
  RoomItem,     // /api/rooms/{room}: GET, DELETE
  RoomLock,     // /api/rooms/{room}/lock: POST, DELETE (the teacher)
  Class,        // /api/class/{patch,spotlight,rooms,lock} (the teacher; the action in `path`)
  ClassStream,  // /api/class/ws: the teacher's grid (WebSocket)
  Shader,       // /shaders/{file}: the GLSL sources the renderer compiles, as they are
  Texture,      // /textures/{name}: a texture's exact texels (PNG, or the JPEG file)
  RoomViewers,  // /api/rooms/{room}/viewers: each viewer's link (the teacher)
  RoomShader,   // /api/shader, /api/rooms/{room}/shader: the room's own lighting/deform source
  ClassShader,  // /api/class/shader: one shader for every room of a class (the teacher)
};

struct Route {
  Resource resource = Resource::NotFound;
  // Of room resources (Schema, Params, Frame*, SceneGlb, Mjpeg, WebSocket).
  std::string room{stream::kDefaultRoom};
  std::string path;   // the path part of the target (before '?')
  std::string query;  // after '?', undecoded
};

Route route(std::string_view target);

// "t" of "a=1&t=2.5" (undecoded; nullopt when absent).
std::optional<std::string> query_value(std::string_view query, std::string_view key);

// Percent-decoding; false on a malformed escape or a decoded NUL byte.
bool percent_decode(std::string_view in, std::string& out);

}  // namespace litstream::net
