// What one viewer's link looks like now, as the viewer's session measured it (GET
// /api/rooms/{room}/viewers, the teacher's tiles). Plain data, copied out of the session.
#pragma once

#include <cstdint>
#include <optional>
#include <string>

namespace litstream::stream {

// What a viewer wants per frame: the JPEG (the default), or a frame state to draw itself
// (docs/browser-rendering.md), binary or as JSON.
enum class ViewMode { Server, Browser, BrowserJson };

enum class ViewerKind { WebSocket, Mjpeg };

struct ViewerReport {
  std::string client;  // the viewer's address
  ViewerKind kind = ViewerKind::WebSocket;
  ViewMode mode = ViewMode::Server;
  double fps = 0.0;  // frames (or frame states) written to it a second, lately
  double bytes_per_second = 0.0;
  std::uint64_t frames_sent = 0;
  std::uint64_t dropped = 0;  // replaced by a newer one while its socket was busy
  // The round trip of its latest answered ping; none for MJPEG, nor before the first pong.
  std::optional<double> rtt_seconds;
  double connected_seconds = 0.0;
  // The quality tier of its frames now ("full", "lighter", "small": docs/api.md, "Quality per
  // link"); empty while it draws in the browser.
  std::string tier;
};

}  // namespace litstream::stream
