// Test support: HTTP and WebSocket clients written with Beast, every call bounded in time,
// and JPEG checks with TurboJPEG. No Beast in this header.
#pragma once

#include <chrono>
#include <cstdint>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace litstream::itest {

using namespace std::chrono_literals;

struct HttpResult {
  int status = 0;                              // 0: no response (connection failed or timed out)
  std::map<std::string, std::string> headers;  // lower-case names
  std::string body;
  std::string header(const std::string& name) const {
    const auto it = headers.find(name);
    return it == headers.end() ? std::string() : it->second;
  }
  nlohmann::json json() const { return nlohmann::json::parse(body); }
};

// While one lives, the HTTP and WebSocket clients of this thread connect from `address` (any
// of 127.0.0.0/8 reaches the server on 127.0.0.1): a second machine, as the server sees it
// (the auth throttle counts per address).
class ClientAddress {
 public:
  explicit ClientAddress(std::string address);
  ~ClientAddress();
  ClientAddress(const ClientAddress&) = delete;
  ClientAddress& operator=(const ClientAddress&) = delete;

 private:
  std::string previous_;
};

HttpResult http(std::uint16_t port, const std::string& method, const std::string& target,
                const std::string& body = "",
                const std::vector<std::pair<std::string, std::string>>& headers = {},
                std::chrono::milliseconds timeout = 10s);

// A GET whose response header alone is read (status and headers; body empty): for a stream
// such as MJPEG, or a WebSocket upgrade (101).
HttpResult http_header(std::uint16_t port, const std::string& target,
                       const std::vector<std::pair<std::string, std::string>>& headers = {});

// One keep-alive connection: requests one after another on the same socket (what the
// per-connection limits see).
class HttpConnection {
 public:
  explicit HttpConnection(std::uint16_t port);  // throws when it cannot connect
  ~HttpConnection();
  HttpConnection(const HttpConnection&) = delete;
  HttpConnection& operator=(const HttpConnection&) = delete;
  HttpResult request(const std::string& method, const std::string& target,
                     const std::string& body = "",
                     const std::vector<std::pair<std::string, std::string>>& headers = {},
                     std::chrono::milliseconds timeout = 10s);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// A raw request (bytes as given) and the response read back.
HttpResult http_raw(std::uint16_t port, const std::string& request,
                    std::chrono::milliseconds timeout = 10s);

struct WsMessage {
  bool binary = false;
  std::string data;
};

class WsClient {
 public:
  // Connects and completes the handshake (throws on failure). `receive_buffer`: SO_RCVBUF
  // bytes for the socket (0: the system default), set before connecting. `headers` go with
  // the handshake request (e.g. Origin).
  WsClient(std::uint16_t port, const std::string& target, int receive_buffer = 0,
           const std::vector<std::pair<std::string, std::string>>& headers = {});
  ~WsClient();
  WsClient(const WsClient&) = delete;
  WsClient& operator=(const WsClient&) = delete;

  bool send_text(const std::string& text, std::chrono::milliseconds timeout = 5s);
  bool send_binary(const std::string& data, std::chrono::milliseconds timeout = 5s);
  // The next message, or nullopt on timeout or once the connection closed. A read that
  // times out stays pending and delivers its message on the next call.
  std::optional<WsMessage> read(std::chrono::milliseconds timeout);
  // Skips messages until a text message with this "type".
  std::optional<nlohmann::json> read_type(const std::string& type,
                                          std::chrono::milliseconds timeout);
  struct Frame {
    nlohmann::json meta;
    std::string jpeg;
    std::chrono::steady_clock::time_point arrived;
  };
  // Skips other messages until a frame (metadata, then its binary JPEG).
  std::optional<Frame> read_frame(std::chrono::milliseconds timeout);

  bool closed() const;
  int close_code() const;  // from the peer's close frame, 0 if none

 private:
  bool send_message(const std::string& data, bool binary, std::chrono::milliseconds timeout);
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// The WebSocket frames of a connection as the server cut them, read raw off the socket (a
// WsClient sees whole messages only). The first `count` frame headers after the handshake,
// fewer if `timeout` passes first; payloads are skipped.
struct WsFrameHeader {
  bool fin = false;
  int opcode = 0;  // 0 continuation, 1 text, 2 binary, 8 close
  std::uint64_t length = 0;
};
std::vector<WsFrameHeader> ws_frame_headers(std::uint16_t port, const std::string& target,
                                            int count, std::chrono::milliseconds timeout);

// Sends `payload` as one masked frame (a browser sends every message so, however large),
// then reads until the server's close frame: its code, 1005 if it has none, 0 if the
// connection ended (or `timeout` passed) without one.
int ws_close_code_after_one_frame(std::uint16_t port, const std::string& target, int opcode,
                                  const std::string& payload, std::chrono::milliseconds timeout);
// Sends the header of a masked text frame of `declared` bytes, then 1 KiB of it every 50 ms
// until a write fails because the server has ended the connection: the seconds that took,
// nullopt if it had not within `timeout`.
std::optional<double> ws_seconds_sending_after_close(std::uint16_t port, const std::string& target,
                                                     std::uint64_t declared,
                                                     std::chrono::milliseconds timeout);

// A WebSocket viewer that does the handshake and then neither reads nor writes, so it never
// answers a ping, until drain() reads the frames the server sent it up to the end of the
// connection. Call drain() only once the server has closed it: its reads have no time limit
// but ctest's (see RawWebSocket in clients.cpp). `receive_buffer` as for WsClient.
class SilentWsClient {
 public:
  SilentWsClient(std::uint16_t port, const std::string& target, int receive_buffer = 0);
  ~SilentWsClient();
  SilentWsClient(const SilentWsClient&) = delete;
  SilentWsClient& operator=(const SilentWsClient&) = delete;
  struct Drained {
    std::vector<WsFrameHeader> frames;
    bool ended = false;  // the connection ended (end of stream or reset), no other error
  };
  Drained drain();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// GET of a multipart/x-mixed-replace stream; parts are read one at a time.
class MjpegClient {
 public:
  MjpegClient(std::uint16_t port, const std::string& target);
  ~MjpegClient();
  int status() const { return status_; }
  const std::string& content_type() const { return content_type_; }
  // The body of the next part (its Content-Length bytes), nullopt on timeout or close.
  std::optional<std::string> next_part(std::chrono::milliseconds timeout);

 private:
  bool fill(std::chrono::steady_clock::time_point deadline);  // reads more bytes into data_
  struct Impl;
  std::unique_ptr<Impl> impl_;
  int status_ = 0;
  std::string content_type_;
  std::string boundary_;
  std::string data_;
};

struct Jpeg {
  int width = 0;
  int height = 0;
  double mean = 0.0;  // mean of all RGB samples, 0..255
};
// Decodes with TurboJPEG; nullopt when the bytes are not a valid JPEG.
std::optional<Jpeg> decode_jpeg(const std::string& bytes);

// An 8-bit RGBA picture, rows top-down.
struct Rgba {
  int width = 0;
  int height = 0;
  std::vector<unsigned char> pixels;  // width * height * 4
};
// Decodes with libpng; nullopt when the bytes are not a valid PNG.
std::optional<Rgba> decode_png(const std::string& bytes);

// The value of a metric line "name{labels} value" (labels as written, "" for none).
double metric(const std::string& text, const std::string& name_and_labels);

}  // namespace litstream::itest
