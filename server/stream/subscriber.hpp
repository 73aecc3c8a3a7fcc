// What a viewer (WebSocket or MJPEG session) receives from its room. Called from the encoder
// and request threads: implementations must not block (store the latest, wake their socket).
#pragma once

#include <cstdint>
#include <memory>
#include <string>

#include "params/params.hpp"
#include "stream/frame.hpp"

namespace litstream::stream {

// An immutable snapshot of a room's parameters.
struct ParamsState {
  std::uint64_t version = 0;
  params::Params params;
  std::string json;     // the parameter document as JSON text
  std::string message;  // the "params" message of it (protocol::ParamsMessage), built once
};
using ParamsStatePtr = std::shared_ptr<const ParamsState>;

class Subscriber {
 public:
  virtual ~Subscriber() = default;
  virtual void on_frame(FramePtr frame) = 0;
  virtual void on_params(ParamsStatePtr state) = 0;
  // The room was deleted: end the connection (WebSocket close, end of the MJPEG stream).
  virtual void on_room_closed() {}
  // The room's frames stopped rendering ("render failed: why"): told once when that starts,
  // and to a viewer joining while it lasts. Frames simply resume when they render again.
  virtual void on_render_error(const std::string& /*message*/) {}
};

}  // namespace litstream::stream
