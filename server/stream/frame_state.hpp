// A frame state: what a browser-mode viewer draws for one frame (docs/browser-rendering.md),
// built once per frame on a render thread from the same draw list the renderer draws, and
// shared read-only by every browser viewer of the room.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "params/params.hpp"

namespace litstream::stream {

struct FrameState {
  std::uint64_t seq = 0;      // shared with the room's frames
  std::uint64_t version = 0;  // params version
  double time = 0.0;          // animation time, seconds
  std::string binary;         // the binary message ("LSF1 ...")
  std::string json;           // the JSON "state" message; empty unless asked for
};
using FrameStatePtr = std::shared_ptr<const FrameState>;

// `textures`: the texture names in the schema's order (the binary form sends an index).
// Throws std::invalid_argument for a frame the binary form cannot carry (more than 65535
// draws, a size over 65535, a texture not in `textures`).
FrameStatePtr make_frame_state(const params::Params& params, double t, std::uint64_t seq,
                               std::uint64_t version, const std::vector<std::string>& textures,
                               bool with_json);

// The binary layout's sizes (docs/browser-rendering.md).
inline constexpr std::size_t kFrameStateHeaderBytes = 132;
inline constexpr std::size_t kFrameStateDrawBytes = 24;

}  // namespace litstream::stream
