// One encoded frame: the image bytes and what it shows. Encoded once, shared read-only by every
// viewer of its room (std::shared_ptr<const Frame>).
#pragma once

#include <chrono>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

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
};

using FramePtr = std::shared_ptr<const Frame>;

}  // namespace litstream::stream
