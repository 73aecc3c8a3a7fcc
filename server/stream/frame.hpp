// One encoded frame: the image bytes and what it shows. Encoded once, shared read-only by every
// viewer of its room (std::shared_ptr<const Frame>).
#pragma once

#include <array>
#include <chrono>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "stream/tier.hpp"

namespace litstream::stream {

// How a frame is encoded: JPEG for every viewer; PNG (lossless) for a snapshot asked as PNG.
enum class ImageEncoding { Jpeg, Png };

struct Frame {
  std::vector<std::uint8_t> image;  // a complete JPEG (or PNG, see encoding)
  ImageEncoding encoding = ImageEncoding::Jpeg;
  std::uint64_t seq = 0;      // per room, increasing in render order
  std::uint64_t version = 0;  // params version it was rendered with
  double time = 0.0;          // animation time, seconds
  int width = 0;
  int height = 0;
  std::chrono::steady_clock::time_point render_start;
  std::chrono::steady_clock::time_point encoded_at;
  // The "frame" message announcing it (protocol::FrameMessage), built once for every viewer.
  std::string meta_json;
  // Its tier, what it is for, and the other tiers of the same picture encoded for the room's
  // viewers (stream/tier.hpp): the room publishes the heaviest one with the others in `tiers`.
  Tier tier = Tier::Full;
  FrameRole role = FrameRole::Live;
  std::array<std::shared_ptr<const Frame>, kTierCount> tiers{};
};

using FramePtr = std::shared_ptr<const Frame>;

// The picture of `frame` at `want`, else at the nearest tier encoded (lighter first: never more
// bytes than the viewer asked for while one exists, else the heavier).
inline FramePtr frame_at_tier(const FramePtr& frame, Tier want) {
  if (!frame) return frame;
  // The published frame is not in its own `tiers` (that would be a cycle of owners).
  const auto at = [&](std::size_t t) {
    return t == static_cast<std::size_t>(frame->tier) ? frame : frame->tiers[t];
  };
  for (auto t = static_cast<std::size_t>(want); t < kTierCount; ++t)
    if (auto f = at(t)) return f;
  for (auto t = static_cast<std::size_t>(want); t-- > 0;)
    if (auto f = at(t)) return f;
  return frame;
}

}  // namespace litstream::stream
