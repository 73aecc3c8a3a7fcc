// Every WebSocket message the server sends, defined once (docs/api.md and docs/classroom.md
// describe the same): a struct per message with its type (kType) and nlohmann's to_json, so
// every sender builds it the same way. Keys keep the order written here ("type" first), which
// readers may rely on. What clients send: client_messages.hpp; both lists: message_types.hpp.
#pragma once

#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "protocol/wire.hpp"

namespace litstream::protocol {

// --- to a viewer (/ws) ---

// Announces the binary message that follows it: one complete JPEG.
struct FrameMessage {
  static constexpr std::string_view kType = "frame";
  std::uint64_t seq = 0;      // per room, increasing in render order
  std::uint64_t version = 0;  // the params version the frame was rendered with
  double time = 0.0;          // animation time, seconds
  int width = 0;
  int height = 0;
  std::size_t bytes = 0;  // size of the JPEG
  // Its quality tier: "full", "lighter" (lower quality) or "small" (half size), for this viewer.
  std::string_view tier = "full";
  // What it is for: "live" (animation, a change), "interactive" (a drag: lighter on purpose)
  // or "still" (the full-quality picture after a drag).
  std::string_view role = "live";
};

// The room's whole parameter document: on connect and after every change.
struct ParamsMessage {
  static constexpr std::string_view kType = "params";
  std::uint64_t version = 0;
  Json params;
};

// The room's shader (docs/api.md, GET /api/rooms/{room}/shader has the same keys): on connect
// when it is the room's own, and after every change. Each file's source, and its origin:
// "lecture" (the lecture's own file) or "room" (the room's own text).
struct ShaderFile {
  std::string source;
  bool own = false;
};
struct ShaderMessage {
  static constexpr std::string_view kType = "shader";
  std::uint64_t version = 0;
  ShaderFile lighting;
  ShaderFile deform;
  std::string fallback = {};  // why the room went back to the lecture's by itself ("": it did not)
};

// Once a second, for this viewer.
struct StatsMessage {
  static constexpr std::string_view kType = "stats";
  double fps = 0.0;
  long long bytes_per_second = 0;
  std::size_t viewers = 0;
  std::string room;
  double room_fps = 0.0;
  std::uint64_t frames_sent = 0;
  std::uint64_t frames_dropped = 0;
};

// A message refused (path: JSON pointer of the culprit, "" for the whole message) or a room
// whose frames fail to render; the connection stays open.
struct ErrorMessage {
  static constexpr std::string_view kType = "error";
  std::string error;
  std::string path;
  std::optional<long long> retry_after_ms;  // over the message rate limit
  // A refused shader: each error at the student's line, as PUT /api/rooms/{room}/shader has
  // them ([{"file","line","column","message"}]).
  std::optional<Json> errors{};
};

// The answer to an auth request.
struct AuthReply {
  static constexpr std::string_view kType = "auth";
  bool ok = false;
  std::optional<long long> retry_after_ms;  // refused unread: too many wrong tokens lately
};

// How the teacher holds the viewer's room: sent when it changes, and on joining while any
// differs from the default. `spotlight`: the room whose scene the class is shown (null: none).
// `render`: who the teacher wants to draw ("server", "browser" or "auto"; the page decides).
struct ClassMessage {
  static constexpr std::string_view kType = "class";
  bool locked = false;
  std::string spotlight;
  std::string_view render = "server";
};

// What a browser-mode viewer draws for one frame, as JSON ("format":"json"); the binary form
// (stream/frame_state.cpp, docs/browser-rendering.md) carries the same, more compactly.
struct StateDraw {
  std::string_view mesh;          // "sphere", "small_cube", ...
  std::string_view program;       // "scene" or "marker"
  std::array<float, 16> mv{};     // uMVMatrix, column-major
  std::array<float, 9> normal{};  // uNMatrix, column-major
};
struct StateMessage {
  static constexpr std::string_view kType = "state";
  std::uint64_t seq = 0;      // shared with the frames of the room
  std::uint64_t version = 0;  // the params version it was computed with
  double time = 0.0;          // animation time, seconds
  float phase = 0.0f;         // uPhase
  float deform = 0.0f;        // uDeform
  int width = 0;
  int height = 0;
  std::string texture;
  std::array<float, 3> background{};
  std::array<float, 3> marker_colour{};  // the marker program's uColor
  std::array<float, 16> projection{};    // uPMatrix, column-major
  std::vector<StateDraw> draws;
};

// The answer to a view request, once it applies.
struct ViewReply {
  static constexpr std::string_view kType = "view";
  std::string render;  // "server" or "browser"
  std::string format;  // "jpeg" (server), "binary" or "json" (browser)
};

// --- to the teacher's grid (/api/class/ws; its "auth" answer is AuthReply, errors ErrorMessage)
// ---

// Once a second: the listing of GET /api/rooms[?class=] (net/room_listing.hpp), after the type.
struct RoomsMessage {
  static constexpr std::string_view kType = "rooms";
  Json listing;  // an object: "rooms", "max_rooms", ...
};

// Announces the binary message that follows it: a room's small picture, one complete JPEG.
struct TileMessage {
  static constexpr std::string_view kType = "tile";
  std::string room;
  int width = 0;
  int height = 0;
  std::uint64_t version = 0;  // the params version of the picture
  double time = 0.0;          // its animation time, seconds
  std::size_t bytes = 0;      // size of the JPEG
};

// One decimal: what people read in fps figures.
inline double tenths(double v) { return std::round(v * 10.0) / 10.0; }

inline void to_json(Json& j, const FrameMessage& m) {
  j = Json{{"type", m.kType},  {"seq", m.seq},     {"version", m.version},
           {"time", m.time},   {"width", m.width}, {"height", m.height},
           {"bytes", m.bytes}, {"tier", m.tier},   {"role", m.role}};
}

inline void to_json(Json& j, const ParamsMessage& m) {
  j = Json{{"type", m.kType}, {"version", m.version}, {"params", m.params}};
}

inline void to_json(Json& j, const ShaderFile& f) {
  j = Json{{"source", f.source}, {"origin", f.own ? "room" : "lecture"}};
}

// The document of GET /api/rooms/{room}/shader: the message without its type.
inline Json shader_document(const ShaderMessage& m) {
  Json doc{{"lighting", m.lighting}, {"deform", m.deform}, {"version", m.version}};
  if (!m.fallback.empty()) doc["fallback"] = m.fallback;
  return doc;
}

inline void to_json(Json& j, const ShaderMessage& m) {
  j = Json{{"type", m.kType}};
  const Json document = shader_document(m);  // alive through the loop
  for (const auto& [key, value] : document.items()) j[key] = value;
}

inline void to_json(Json& j, const StatsMessage& m) {
  j = Json{{"type", m.kType},
           {"fps", tenths(m.fps)},
           {"bytes_per_second", m.bytes_per_second},
           {"viewers", m.viewers},
           {"room", m.room},
           {"room_fps", tenths(m.room_fps)},
           {"frames_sent", m.frames_sent},
           {"frames_dropped", m.frames_dropped}};
}

inline void to_json(Json& j, const ErrorMessage& m) {
  j = Json{{"type", m.kType}, {"error", m.error}, {"path", m.path}};
  if (m.retry_after_ms) j["retry_after_ms"] = *m.retry_after_ms;
  if (m.errors) j["errors"] = *m.errors;
}

inline void to_json(Json& j, const AuthReply& m) {
  j = Json{{"type", m.kType}, {"ok", m.ok}};
  if (m.retry_after_ms) j["retry_after_ms"] = *m.retry_after_ms;
}

inline void to_json(Json& j, const ClassMessage& m) {
  j = Json{{"type", m.kType},
           {"locked", m.locked},
           {"spotlight", m.spotlight.empty() ? Json(nullptr) : Json(m.spotlight)},
           {"render", m.render}};
}

inline void to_json(Json& j, const StateDraw& d) {
  j = Json{{"mesh", d.mesh}, {"program", d.program}, {"mv", d.mv}, {"normal", d.normal}};
}

inline void to_json(Json& j, const StateMessage& m) {
  j = Json{{"type", m.kType},
           {"seq", m.seq},
           {"version", m.version},
           {"time", m.time},
           {"phase", m.phase},
           {"deform", m.deform},
           {"width", m.width},
           {"height", m.height},
           {"texture", m.texture},
           {"background", m.background},
           {"marker_colour", m.marker_colour},
           {"projection", m.projection},
           {"draws", m.draws}};
}

inline void to_json(Json& j, const ViewReply& m) {
  j = Json{{"type", m.kType}, {"render", m.render}, {"format", m.format}};
}

// The type first, then the listing's own keys in its order.
inline void to_json(Json& j, const RoomsMessage& m) {
  j = Json{{"type", m.kType}};
  for (const auto& [key, value] : m.listing.items()) j[key] = value;
}

inline void to_json(Json& j, const TileMessage& m) {
  j = Json{{"type", m.kType},      {"room", m.room}, {"width", m.width}, {"height", m.height},
           {"version", m.version}, {"time", m.time}, {"bytes", m.bytes}};
}

}  // namespace litstream::protocol
