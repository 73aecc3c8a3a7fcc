// One blocking HTTP GET on loopback with a deadline (the bench reads /api/schema with it).
#pragma once

#include <chrono>
#include <cstdint>
#include <string>

namespace litstream::bench {

struct HttpReply {
  int status = 0;  // 0: no answer
  std::string body;
};

HttpReply http_get(std::uint16_t port, const std::string& target,
                   std::chrono::milliseconds timeout = std::chrono::seconds(5));

}  // namespace litstream::bench
