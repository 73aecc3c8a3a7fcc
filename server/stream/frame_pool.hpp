// A fixed set of RGBA frame buffers that the render threads draw into and the encoders read
// from, handed out by index (as µStreamer's ring): acquire() gives the caller a free buffer
// that is then its own, and whoever holds it last gives it back with release().
// Not synchronised: the owner guards acquire/release with its own mutex. The pixels need no
// lock: a buffer has exactly one holder at a time, and only the holder touches it.
#pragma once

#include <cstddef>
#include <optional>
#include <vector>

#include "render/renderer.hpp"

namespace litstream::stream {

class FramePool {
 public:
  explicit FramePool(int count);

  bool available() const { return !free_.empty(); }
  std::optional<int> acquire();  // a free buffer's index, now the caller's; nullopt when none
  void release(int index);       // the holder gives `index` back
  render::RgbaFrame& at(int index) { return buffers_[static_cast<std::size_t>(index)]; }

 private:
  std::vector<render::RgbaFrame> buffers_;
  std::vector<int> free_;
};

}  // namespace litstream::stream
