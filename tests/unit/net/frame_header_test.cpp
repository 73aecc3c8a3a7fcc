// The server's WebSocket frame header (ws/frame_header.hpp), which write_now() puts before a
// message: RFC 6455's FIN + opcode byte and its three length forms, at their boundaries.
#include "ws/frame_header.hpp"

#include <gtest/gtest.h>

#include <string>

namespace litstream::ws {
namespace {

std::string header(bool text, std::size_t length) {
  return std::string(FrameHeader(text, length).bytes());
}

TEST(FrameHeader, ShortLengthsTakeOneByte) {
  EXPECT_EQ(header(true, 0), std::string("\x81\x00", 2));
  EXPECT_EQ(header(false, 125), std::string("\x82\x7d", 2));
}

TEST(FrameHeader, LengthsUpTo65535TakeTwoMoreBytes) {
  EXPECT_EQ(header(false, 126), std::string("\x82\x7e\x00\x7e", 4));
  EXPECT_EQ(header(true, 900), std::string("\x81\x7e\x03\x84", 4));
  EXPECT_EQ(header(false, 65535), std::string("\x82\x7e\xff\xff", 4));
}

TEST(FrameHeader, LongerLengthsTakeEightMoreBytes) {
  EXPECT_EQ(header(false, 65536), std::string("\x82\x7f\x00\x00\x00\x00\x00\x01\x00\x00", 10));
  EXPECT_EQ(header(false, 33000 * 100),
            std::string("\x82\x7f\x00\x00\x00\x00\x00\x32\x5a\xa0", 10));
}

}  // namespace
}  // namespace litstream::ws
