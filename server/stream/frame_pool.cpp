#include "stream/frame_pool.hpp"

#include <algorithm>
#include <stdexcept>
#include <string>

namespace litstream::stream {

FramePool::FramePool(int count) : buffers_(static_cast<std::size_t>(std::max(1, count))) {
  for (int i = static_cast<int>(buffers_.size()) - 1; i >= 0; --i) free_.push_back(i);
}

std::optional<int> FramePool::acquire() {
  if (free_.empty()) return std::nullopt;
  const int index = free_.back();
  free_.pop_back();
  return index;
}

void FramePool::release(int index) {
  if (index < 0 || std::size_t(index) >= buffers_.size() ||
      std::find(free_.begin(), free_.end(), index) != free_.end())
    throw std::logic_error("FramePool::release of a buffer that is not held: " +
                           std::to_string(index));
  free_.push_back(index);
}

}  // namespace litstream::stream
