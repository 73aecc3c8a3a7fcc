// One blocking HTTP request on loopback with a deadline: the bench reads /api/schema with it,
// and sets up rooms and the class as a teacher's page would (POST with a bearer token).
#pragma once

#include <chrono>
#include <cstdint>
#include <string>

namespace litstream::bench {

struct HttpReply {
  int status = 0;  // 0: no answer
  std::string body;
};

struct HttpCall {
  std::string method = "GET";
  std::string target;
  std::string json_body;     // sent as application/json when not empty
  std::string bearer_token;  // Authorization: Bearer ... when not empty
};

HttpReply http_request(std::uint16_t port, const HttpCall& call,
                       std::chrono::milliseconds timeout = std::chrono::seconds(5));

inline HttpReply http_get(std::uint16_t port, const std::string& target,
                          std::chrono::milliseconds timeout = std::chrono::seconds(5)) {
  return http_request(port, HttpCall{"GET", target, "", ""}, timeout);
}

}  // namespace litstream::bench
