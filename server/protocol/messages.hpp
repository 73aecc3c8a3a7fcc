// Every WebSocket message of the protocol, defined once (docs/api.md describes the same):
// a struct per message with nlohmann's to_json, so every sender builds it the same way.
// Keys keep the order written here ("type" first), which readers may rely on.
#pragma once

#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

namespace litstream::protocol {

using Json = nlohmann::ordered_json;

// --- server → client ---

// Announces the binary message that follows it: one complete JPEG.
struct FrameMessage {
  std::uint64_t seq = 0;      // per room, increasing in render order
  std::uint64_t version = 0;  // the params version the frame was rendered with
  double time = 0.0;          // animation time, seconds
  int width = 0;
  int height = 0;
  std::size_t bytes = 0;  // size of the JPEG
};

// The room's whole parameter document: on connect and after every change.
struct ParamsMessage {
  std::uint64_t version = 0;
  Json params;
};

// Once a second, for this viewer.
struct StatsMessage {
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
  std::string error;
  std::string path;
  std::optional<long long> retry_after_ms;  // over the message rate limit
};

// The answer to an auth request.
struct AuthReply {
  bool ok = false;
  std::optional<long long> retry_after_ms;  // refused unread: too many wrong tokens lately
};

// How the teacher holds the viewer's room: sent when it changes, and on joining while either
// holds. `spotlight`: the room whose scene the class is shown (null: none).
struct ClassMessage {
  bool locked = false;
  std::string spotlight;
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
  std::string render;  // "server" or "browser"
  std::string format;  // "jpeg" (server), "binary" or "json" (browser)
};

// --- client → server ---
// {"type":"params","patch":{...}}: a JSON merge patch of the room's parameters.
// {"type":"auth","token":"..."}: write permission for a protected room.
// {"type":"view","render":"browser"|"server"[,"format":"binary"|"json"]}: browser rendering.
inline constexpr std::string_view kParamsRequest = "params";
inline constexpr std::string_view kAuthRequest = "auth";
inline constexpr std::string_view kViewRequest = "view";

// One decimal: what people read in fps figures.
inline double tenths(double v) { return std::round(v * 10.0) / 10.0; }

inline void to_json(Json& j, const FrameMessage& m) {
  j = Json{{"type", "frame"},  {"seq", m.seq},       {"version", m.version}, {"time", m.time},
           {"width", m.width}, {"height", m.height}, {"bytes", m.bytes}};
}

inline void to_json(Json& j, const ParamsMessage& m) {
  j = Json{{"type", "params"}, {"version", m.version}, {"params", m.params}};
}

inline void to_json(Json& j, const StatsMessage& m) {
  j = Json{{"type", "stats"},
           {"fps", tenths(m.fps)},
           {"bytes_per_second", m.bytes_per_second},
           {"viewers", m.viewers},
           {"room", m.room},
           {"room_fps", tenths(m.room_fps)},
           {"frames_sent", m.frames_sent},
           {"frames_dropped", m.frames_dropped}};
}

inline void to_json(Json& j, const ErrorMessage& m) {
  j = Json{{"type", "error"}, {"error", m.error}, {"path", m.path}};
  if (m.retry_after_ms) j["retry_after_ms"] = *m.retry_after_ms;
}

inline void to_json(Json& j, const AuthReply& m) {
  j = Json{{"type", "auth"}, {"ok", m.ok}};
  if (m.retry_after_ms) j["retry_after_ms"] = *m.retry_after_ms;
}

inline void to_json(Json& j, const ClassMessage& m) {
  j = Json{{"type", "class"},
           {"locked", m.locked},
           {"spotlight", m.spotlight.empty() ? Json(nullptr) : Json(m.spotlight)}};
}

inline void to_json(Json& j, const StateDraw& d) {
  j = Json{{"mesh", d.mesh}, {"program", d.program}, {"mv", d.mv}, {"normal", d.normal}};
}

inline void to_json(Json& j, const StateMessage& m) {
  j = Json{{"type", "state"},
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
  j = Json{{"type", "view"}, {"render", m.render}, {"format", m.format}};
}

// The text of a message as it goes on the wire. Invalid UTF-8 in a string (an error quoting
// client input) is replaced, never thrown.
template <typename Message>
std::string wire_text(const Message& m) {
  return Json(m).dump(-1, ' ', false, Json::error_handler_t::replace);
}

}  // namespace litstream::protocol
