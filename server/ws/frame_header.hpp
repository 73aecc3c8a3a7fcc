// The header of one unmasked, unfragmented WebSocket frame (RFC 6455 5.2) as a server sends
// it: FIN, the text or binary opcode, and the payload's length in 1, 3 or 9 bytes.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <string_view>

namespace litstream::ws {

class FrameHeader {
 public:
  FrameHeader(bool text, std::size_t length) {
    bytes_[0] = static_cast<char>(0x80 | (text ? 0x1 : 0x2));
    if (length < 126) {
      bytes_[1] = static_cast<char>(length);
      size_ = 2;
    } else if (length <= 0xffff) {
      bytes_[1] = 126;
      put_length(length, 2);
      size_ = 4;
    } else {
      bytes_[1] = 127;
      put_length(length, 8);
      size_ = 10;
    }
  }
  std::string_view bytes() const { return {bytes_.data(), size_}; }

 private:
  void put_length(std::uint64_t length, std::size_t width) {  // big-endian, after byte 1
    for (std::size_t i = 0; i < width; ++i)
      bytes_[1 + width - i] = static_cast<char>((length >> (8 * i)) & 0xff);
  }

  std::array<char, 10> bytes_{};
  std::size_t size_ = 0;
};

}  // namespace litstream::ws
