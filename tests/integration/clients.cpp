#include "clients.hpp"

#include <png.h>
#include <turbojpeg.h>

#include <array>
#include <boost/asio/connect.hpp>
#include <boost/asio/io_context.hpp>
#include <boost/asio/ip/tcp.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/http.hpp>
#include <functional>
#include <sstream>
#include <stdexcept>
#include <thread>

#include "ws/stream.hpp"

namespace litstream::itest {

namespace beast = boost::beast;
namespace bhttp = beast::http;
namespace asio = boost::asio;
using tcp = asio::ip::tcp;

namespace {

thread_local std::string client_address;  // "" : the system's choice (127.0.0.1)

// Binds `socket` to the ClientAddress in force, if any (opening it first).
void bind_client_address(tcp::socket& socket) {
  if (client_address.empty()) return;
  if (!socket.is_open()) socket.open(tcp::v4());
  socket.bind(tcp::endpoint(asio::ip::make_address(client_address), 0));
}

}  // namespace

ClientAddress::ClientAddress(std::string address) : previous_(std::move(client_address)) {
  client_address = std::move(address);
}
ClientAddress::~ClientAddress() { client_address = std::move(previous_); }

namespace {

// Runs the context until `done` or the deadline.
bool run_until(asio::io_context& ioc, const bool& done,
               std::chrono::steady_clock::time_point deadline) {
  ioc.restart();
  while (!done && std::chrono::steady_clock::now() < deadline) {
    if (ioc.run_one_until(deadline) == 0 && ioc.stopped()) ioc.restart();
  }
  return done;
}

// What of the response is read: all of it, no body (the answer to HEAD), or the header only
// (a stream whose body never ends).
enum class Read { Whole, NoBody, HeaderOnly };

// Reads one response from `stream` (the connection is closed when none comes in time).
HttpResult read_response(asio::io_context& ioc, beast::tcp_stream& stream,
                         beast::flat_buffer& buffer, std::chrono::steady_clock::time_point deadline,
                         Read read);

HttpResult exchange(std::uint16_t port,
                    const std::function<void(beast::tcp_stream&, std::function<void()>)>& send,
                    std::chrono::milliseconds timeout, Read read = Read::Whole) {
  asio::io_context ioc;
  beast::tcp_stream stream(ioc);
  HttpResult result;
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  bool connected = false;
  beast::error_code ec;
  bind_client_address(stream.socket());
  stream.async_connect(tcp::endpoint(asio::ip::make_address("127.0.0.1"), port),
                       [&](beast::error_code e) {
                         ec = e;
                         connected = true;
                       });
  if (!run_until(ioc, connected, deadline) || ec) return result;
  bool written = false;
  send(stream, [&] { written = true; });
  run_until(ioc, written, deadline);  // a write refused midway (413, 431) still gets read
  beast::flat_buffer buffer;
  return read_response(ioc, stream, buffer, deadline, read);
}

using RequestPtr = std::shared_ptr<bhttp::request<bhttp::string_body>>;

RequestPtr make_request(const std::string& method, const std::string& target,
                        const std::string& body,
                        const std::vector<std::pair<std::string, std::string>>& headers) {
  auto req = std::make_shared<bhttp::request<bhttp::string_body>>();
  req->method_string(method);
  req->target(target);
  req->version(11);
  req->set(bhttp::field::host, "127.0.0.1");
  for (const auto& [k, v] : headers) req->set(k, v);
  req->body() = body;
  if (!body.empty() || method == "PATCH" || method == "PUT" || method == "POST")
    req->prepare_payload();
  return req;
}

HttpResult read_response(asio::io_context& ioc, beast::tcp_stream& stream,
                         beast::flat_buffer& buffer, std::chrono::steady_clock::time_point deadline,
                         Read read) {
  HttpResult result;
  beast::error_code ec;
  bhttp::response_parser<bhttp::string_body> parser;
  parser.body_limit(64u << 20);
  parser.skip(read ==
              Read::NoBody);  // a reply to HEAD has no body whatever its Content-Length says
  bool read_done = false;
  const auto on_read = [&](beast::error_code e, std::size_t) {
    ec = e;
    read_done = true;
  };
  if (read == Read::HeaderOnly) bhttp::async_read_header(stream, buffer, parser, on_read);
  else bhttp::async_read(stream, buffer, parser, on_read);
  if (!run_until(ioc, read_done, deadline) || (ec && !parser.is_header_done())) {
    beast::error_code ignored;
    stream.socket().close(ignored);
    return result;
  }
  const auto& res = parser.get();
  result.status = static_cast<int>(res.result_int());
  for (const auto& f : res) {
    std::string name(f.name_string());
    for (char& c : name) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    result.headers[name] = std::string(f.value());
  }
  result.body = res.body();
  return result;
}

}  // namespace

HttpResult http(std::uint16_t port, const std::string& method, const std::string& target,
                const std::string& body,
                const std::vector<std::pair<std::string, std::string>>& headers,
                std::chrono::milliseconds timeout) {
  auto req = make_request(method, target, body, headers);
  return exchange(
      port,
      [req](beast::tcp_stream& s, std::function<void()> done) {
        bhttp::async_write(s, *req, [req, done](beast::error_code, std::size_t) { done(); });
      },
      timeout, method == "HEAD" ? Read::NoBody : Read::Whole);
}

HttpResult http_header(std::uint16_t port, const std::string& target,
                       const std::vector<std::pair<std::string, std::string>>& headers) {
  auto req = make_request("GET", target, "", headers);
  return exchange(
      port,
      [req](beast::tcp_stream& s, std::function<void()> done) {
        bhttp::async_write(s, *req, [req, done](beast::error_code, std::size_t) { done(); });
      },
      10s, Read::HeaderOnly);
}

struct HttpConnection::Impl {
  asio::io_context ioc;
  beast::tcp_stream stream{ioc};
  beast::flat_buffer buffer;
};

HttpConnection::HttpConnection(std::uint16_t port) : impl_(std::make_unique<Impl>()) {
  bool done = false;
  beast::error_code ec;
  bind_client_address(impl_->stream.socket());
  impl_->stream.async_connect(tcp::endpoint(asio::ip::make_address("127.0.0.1"), port),
                              [&](beast::error_code e) {
                                ec = e;
                                done = true;
                              });
  if (!run_until(impl_->ioc, done, std::chrono::steady_clock::now() + 10s) || ec)
    throw std::runtime_error("http connect failed: " + ec.message());
}

HttpConnection::~HttpConnection() {
  beast::error_code ignored;
  impl_->stream.socket().close(ignored);
}

HttpResult HttpConnection::request(const std::string& method, const std::string& target,
                                   const std::string& body,
                                   const std::vector<std::pair<std::string, std::string>>& headers,
                                   std::chrono::milliseconds timeout) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  auto req = make_request(method, target, body, headers);
  bool written = false;
  beast::error_code ec;
  bhttp::async_write(impl_->stream, *req, [&](beast::error_code e, std::size_t) {
    ec = e;
    written = true;
  });
  if (!run_until(impl_->ioc, written, deadline) || ec) return {};
  return read_response(impl_->ioc, impl_->stream, impl_->buffer, deadline,
                       method == "HEAD" ? Read::NoBody : Read::Whole);
}

HttpResult http_raw(std::uint16_t port, const std::string& request,
                    std::chrono::milliseconds timeout) {
  auto data = std::make_shared<std::string>(request);
  return exchange(
      port,
      [data](beast::tcp_stream& s, std::function<void()> done) {
        asio::async_write(s, asio::buffer(*data),
                          [data, done](beast::error_code, std::size_t) { done(); });
      },
      timeout);
}

namespace {

// A WebSocket connection spoken byte by byte, to see and send frames as they are on the wire
// (ws::Stream hides them). Its reads and writes are synchronous, which tcp_stream's expiry
// does not bound: a server that stops mid-frame is caught by ctest's timeout.
class RawWebSocket {
 public:
  // `receive_buffer`: SO_RCVBUF bytes, set before connecting (0: the system default).
  RawWebSocket(std::uint16_t port, const std::string& target, std::chrono::milliseconds timeout,
               int receive_buffer = 0)
      : stream_(ioc_) {
    if (receive_buffer > 0) {
      stream_.socket().open(tcp::v4());
      stream_.socket().set_option(asio::socket_base::receive_buffer_size(receive_buffer));
    }
    stream_.expires_after(timeout);
    stream_.connect(tcp::endpoint(asio::ip::make_address("127.0.0.1"), port));
    const std::string upgrade = "GET " + target +
                                " HTTP/1.1\r\nHost: 127.0.0.1\r\nUpgrade: websocket\r\n"
                                "Connection: Upgrade\r\nSec-WebSocket-Version: 13\r\n"
                                "Sec-WebSocket-Key: dGhlIHNhbXBsZSBub25jZQ==\r\n\r\n";
    asio::write(stream_, asio::buffer(upgrade));
    while (data_.find("\r\n\r\n") == std::string::npos)
      if (!fill(data_.size() + 1)) throw std::runtime_error("no WebSocket handshake answer");
    if (data_.rfind("HTTP/1.1 101", 0) != 0)
      throw std::runtime_error("handshake refused: " + data_);
    data_.erase(0, data_.find("\r\n\r\n") + 4);
  }

  bool ended() const { return ec_ == asio::error::eof || ec_ == asio::error::connection_reset; }

  // The next frame from the server (never masked), nullopt once the connection ends or times out.
  std::optional<std::pair<WsFrameHeader, std::string>> next_frame() {
    if (!fill(2)) return std::nullopt;
    const auto byte = [&](std::size_t i) { return static_cast<unsigned char>(data_[i]); };
    WsFrameHeader h{(byte(0) & 0x80) != 0, byte(0) & 0x0f, std::uint64_t(byte(1) & 0x7f)};
    const std::size_t extra = h.length == 126 ? 2 : h.length == 127 ? 8 : 0;
    if (!fill(2 + extra)) return std::nullopt;
    if (extra) h.length = 0;
    for (std::size_t i = 0; i < extra; ++i) h.length = (h.length << 8) | byte(2 + i);
    if (!fill(2 + extra + h.length)) return std::nullopt;
    std::string payload = data_.substr(2 + extra, h.length);
    data_.erase(0, 2 + extra + h.length);
    return std::pair{h, std::move(payload)};
  }

  // One final, masked frame in a single write, as a browser sends a message of any size.
  void send_frame(int opcode, const std::string& payload) {
    send_header(opcode, payload.size());
    if (!send_payload(payload)) throw std::runtime_error("write: " + ec_.message());
  }

  // The header of one final, masked frame of `length` bytes; send_payload() sends them.
  void send_header(int opcode, std::uint64_t length) {
    std::string header{static_cast<char>(0x80 | opcode)};
    const int length_bytes = length < 126 ? 0 : length < 65536 ? 2 : 8;
    header += static_cast<char>(0x80 | (length_bytes == 0   ? length
                                        : length_bytes == 2 ? 126
                                                            : 127));
    for (int i = length_bytes - 1; i >= 0; --i)
      header += static_cast<char>((length >> (8 * i)) & 0xff);
    header.append(kMask, 4);
    asio::write(stream_, asio::buffer(header));
    masked_ = 0;
  }

  // More of the frame's payload, masked; false once the connection is gone.
  bool send_payload(const std::string& bytes) {
    std::string masked(bytes);
    for (char& c : masked) c = static_cast<char>(c ^ kMask[masked_++ % 4]);
    asio::write(stream_, asio::buffer(masked), ec_);
    return !ec_;
  }

 private:
  bool fill(std::size_t at_least) {  // false on timeout or close
    while (!ec_ && data_.size() < at_least) {
      char chunk[65536];
      const std::size_t n = stream_.read_some(asio::buffer(chunk), ec_);
      data_.append(chunk, n);
    }
    return data_.size() >= at_least;
  }

  static constexpr char kMask[4] = {0x12, 0x34, 0x56, 0x78};
  asio::io_context ioc_;
  beast::tcp_stream stream_;
  std::string data_;
  beast::error_code ec_;
  std::uint64_t masked_ = 0;  // payload bytes of the current frame sent so far
};

}  // namespace

std::vector<WsFrameHeader> ws_frame_headers(std::uint16_t port, const std::string& target,
                                            int count, std::chrono::milliseconds timeout) {
  RawWebSocket ws(port, target, timeout);
  std::vector<WsFrameHeader> headers;
  while (int(headers.size()) < count)
    if (auto frame = ws.next_frame()) headers.push_back(frame->first);
    else break;
  return headers;
}

int ws_close_code_after_one_frame(std::uint16_t port, const std::string& target, int opcode,
                                  const std::string& payload, std::chrono::milliseconds timeout) {
  RawWebSocket ws(port, target, timeout);
  ws.send_frame(opcode, payload);
  while (auto frame = ws.next_frame()) {
    if (frame->first.opcode != 8) continue;
    const auto& body = frame->second;
    return body.size() < 2
               ? 1005
               : (static_cast<unsigned char>(body[0]) << 8) | static_cast<unsigned char>(body[1]);
  }
  return 0;
}

std::optional<double> ws_seconds_sending_after_close(std::uint16_t port, const std::string& target,
                                                     std::uint64_t declared,
                                                     std::chrono::milliseconds timeout) {
  RawWebSocket ws(port, target, timeout);
  ws.send_header(1, declared);
  const auto start = std::chrono::steady_clock::now();
  const std::string piece(1024, 'x');
  while (std::chrono::steady_clock::now() - start < timeout) {
    if (!ws.send_payload(piece))
      return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    std::this_thread::sleep_for(50ms);
  }
  return std::nullopt;
}

// RawWebSocket is this file's own (an unnamed namespace): Impl holds it behind a function.
struct SilentWsClient::Impl {
  std::function<Drained()> drain;
};

SilentWsClient::SilentWsClient(std::uint16_t port, const std::string& target, int receive_buffer)
    : impl_(std::make_unique<Impl>()) {
  auto ws = std::make_shared<RawWebSocket>(port, target, 10s, receive_buffer);
  impl_->drain = [ws] {
    Drained d;
    while (auto frame = ws->next_frame()) d.frames.push_back(frame->first);
    d.ended = ws->ended();
    return d;
  };
}

SilentWsClient::~SilentWsClient() = default;

SilentWsClient::Drained SilentWsClient::drain() { return impl_->drain(); }

struct WsClient::Impl {
  asio::io_context ioc;
  ws::Stream ws{ioc.get_executor()};
  bool read_pending = false;
  bool read_done = false;
  beast::error_code read_ec;
  bool is_closed = false;
};

WsClient::WsClient(std::uint16_t port, const std::string& target, int receive_buffer,
                   const std::vector<std::pair<std::string, std::string>>& headers)
    : impl_(std::make_unique<Impl>()) {
  auto& sock = impl_->ws.socket();
  sock.open(tcp::v4());
  bind_client_address(sock);
  if (receive_buffer > 0) sock.set_option(asio::socket_base::receive_buffer_size(receive_buffer));
  const auto deadline = std::chrono::steady_clock::now() + 10s;
  bool done = false;
  beast::error_code ec;
  impl_->ws.connect(tcp::endpoint(asio::ip::make_address("127.0.0.1"), port), 0ms,
                    [&](beast::error_code e) {
                      ec = e;
                      done = true;
                    });
  if (!run_until(impl_->ioc, done, deadline) || ec)
    throw std::runtime_error("ws connect failed: " + ec.message());
  done = false;
  impl_->ws.handshake("127.0.0.1", target, headers, 64u << 20, false, [&](beast::error_code e) {
    ec = e;
    done = true;
  });
  if (!run_until(impl_->ioc, done, deadline) || ec)
    throw std::runtime_error("ws handshake failed: " +
                             (ec ? ec.message() : std::string("timeout")));
}

WsClient::~WsClient() {
  beast::error_code ignored;
  impl_->ws.socket().close(ignored);
  impl_->ioc.restart();
  impl_->ioc.poll();
}

bool WsClient::send_text(const std::string& text, std::chrono::milliseconds timeout) {
  return send_message(text, false, timeout);
}

bool WsClient::send_binary(const std::string& text, std::chrono::milliseconds timeout) {
  return send_message(text, true, timeout);
}

bool WsClient::send_message(const std::string& text, bool binary,
                            std::chrono::milliseconds timeout) {
  bool done = false;
  beast::error_code ec;
  impl_->ws.write(asio::buffer(text), !binary, [&](beast::error_code e, std::size_t) {
    ec = e;
    done = true;
  });
  const bool ok = run_until(impl_->ioc, done, std::chrono::steady_clock::now() + timeout);
  if (!ok) {  // the write must not outlive `text`
    beast::error_code ignored;
    impl_->ws.socket().close(ignored);
    impl_->is_closed = true;
    run_until(impl_->ioc, done, std::chrono::steady_clock::now() + 1s);
  }
  return ok && !ec;
}

std::optional<WsMessage> WsClient::read(std::chrono::milliseconds timeout) {
  if (impl_->is_closed) return std::nullopt;
  if (!impl_->read_pending) {
    impl_->read_pending = true;
    impl_->read_done = false;
    impl_->ws.read([this](beast::error_code e, std::size_t) {
      impl_->read_ec = e;
      impl_->read_done = true;
    });
  }
  if (!run_until(impl_->ioc, impl_->read_done, std::chrono::steady_clock::now() + timeout))
    return std::nullopt;
  impl_->read_pending = false;
  if (impl_->read_ec) {
    impl_->is_closed = true;
    return std::nullopt;
  }
  return WsMessage{!impl_->ws.got_text(), std::string(impl_->ws.message())};
}

std::optional<nlohmann::json> WsClient::read_type(const std::string& type,
                                                  std::chrono::milliseconds timeout) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  for (int i = 0; i < 100000 && std::chrono::steady_clock::now() < deadline; ++i) {
    auto m = read(std::chrono::duration_cast<std::chrono::milliseconds>(
        deadline - std::chrono::steady_clock::now()));
    if (!m) return std::nullopt;
    if (m->binary) continue;
    auto j = nlohmann::json::parse(m->data);
    if (j.value("type", "") == type) return j;
  }
  return std::nullopt;
}

std::optional<WsClient::Frame> WsClient::read_frame(std::chrono::milliseconds timeout) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  auto left = [&] {
    return std::max(std::chrono::milliseconds(1),
                    std::chrono::duration_cast<std::chrono::milliseconds>(
                        deadline - std::chrono::steady_clock::now()));
  };
  for (int i = 0; i < 100000 && std::chrono::steady_clock::now() < deadline; ++i) {
    auto meta = read_type("frame", left());
    if (!meta) return std::nullopt;
    auto m = read(left());
    if (!m) return std::nullopt;
    if (m->binary) return Frame{*meta, std::move(m->data), std::chrono::steady_clock::now()};
  }
  return std::nullopt;
}

bool WsClient::closed() const { return impl_->is_closed; }

int WsClient::close_code() const { return impl_->ws.close_code(); }

struct MjpegClient::Impl {
  asio::io_context ioc;
  tcp::socket socket{ioc};
  std::array<char, 65536> buf{};
};

MjpegClient::MjpegClient(std::uint16_t port, const std::string& target)
    : impl_(std::make_unique<Impl>()) {
  const auto deadline = std::chrono::steady_clock::now() + 10s;
  bool done = false;
  beast::error_code ec;
  impl_->socket.async_connect(tcp::endpoint(asio::ip::make_address("127.0.0.1"), port),
                              [&](beast::error_code e) {
                                ec = e;
                                done = true;
                              });
  if (!run_until(impl_->ioc, done, deadline) || ec)
    throw std::runtime_error("mjpeg connect failed");
  const std::string req = "GET " + target + " HTTP/1.1\r\nHost: 127.0.0.1\r\n\r\n";
  done = false;
  asio::async_write(impl_->socket, asio::buffer(req), [&](beast::error_code e, std::size_t) {
    ec = e;
    done = true;
  });
  if (!run_until(impl_->ioc, done, deadline) || ec) throw std::runtime_error("mjpeg write failed");
  std::size_t end;
  while ((end = data_.find("\r\n\r\n")) == std::string::npos)
    if (!fill(deadline)) throw std::runtime_error("mjpeg: no response header");
  const std::string head = data_.substr(0, end);
  data_.erase(0, end + 4);
  status_ = std::stoi(head.substr(9, 3));
  std::istringstream lines(head);
  std::string line;
  while (std::getline(lines, line)) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    std::string lower = line;
    for (char& c : lower) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    if (lower.rfind("content-type:", 0) == 0) {
      content_type_ = line.substr(line.find(':') + 2);
      const auto b = content_type_.find("boundary=");
      if (b != std::string::npos) boundary_ = content_type_.substr(b + 9);
    }
  }
}

MjpegClient::~MjpegClient() {
  beast::error_code ignored;
  impl_->socket.close(ignored);
}

bool MjpegClient::fill(std::chrono::steady_clock::time_point deadline) {
  bool done = false;
  beast::error_code ec;
  std::size_t n = 0;
  impl_->socket.async_read_some(asio::buffer(impl_->buf), [&](beast::error_code e, std::size_t k) {
    ec = e;
    n = k;
    done = true;
  });
  if (!run_until(impl_->ioc, done, deadline)) {
    beast::error_code ignored;
    impl_->socket.cancel(ignored);
    run_until(impl_->ioc, done, std::chrono::steady_clock::now() + 1s);
    return false;
  }
  if (ec) return false;
  data_.append(impl_->buf.data(), n);
  return true;
}

std::optional<std::string> MjpegClient::next_part(std::chrono::milliseconds timeout) {
  if (boundary_.empty()) return std::nullopt;
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  const std::string delimiter = "--" + boundary_ + "\r\n";
  std::size_t start, end;
  while ((start = data_.find(delimiter)) == std::string::npos ||
         (end = data_.find("\r\n\r\n", start)) == std::string::npos)
    if (!fill(deadline)) return std::nullopt;
  const std::string head = data_.substr(start, end - start);
  std::string lower = head;
  for (char& c : lower) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  const auto cl = lower.find("content-length:");
  if (cl == std::string::npos) return std::nullopt;
  const std::size_t length = std::stoul(head.substr(cl + 15));
  const std::size_t body = end + 4;
  while (data_.size() < body + length)
    if (!fill(deadline)) return std::nullopt;
  std::string part = data_.substr(body, length);
  data_.erase(0, body + length);
  return part;
}

std::optional<Jpeg> decode_jpeg(const std::string& bytes) {
  tjhandle h = tjInitDecompress();
  if (!h) return std::nullopt;
  int w = 0, ht = 0, sub = 0, cs = 0;
  const auto* data = reinterpret_cast<const unsigned char*>(bytes.data());
  std::optional<Jpeg> out;
  if (bytes.size() > 4 && tjDecompressHeader3(h, data, bytes.size(), &w, &ht, &sub, &cs) == 0) {
    std::vector<unsigned char> rgb(static_cast<std::size_t>(w) * ht * 3);
    if (tjDecompress2(h, data, bytes.size(), rgb.data(), w, 0, ht, TJPF_RGB, 0) == 0) {
      double sum = 0;
      for (unsigned char c : rgb) sum += c;
      out = Jpeg{w, ht, rgb.empty() ? 0.0 : sum / static_cast<double>(rgb.size())};
    }
  }
  tjDestroy(h);
  return out;
}

std::optional<Rgba> decode_png(const std::string& bytes) {
  png_image image{};
  image.version = PNG_IMAGE_VERSION;
  if (!png_image_begin_read_from_memory(&image, bytes.data(), bytes.size())) return std::nullopt;
  image.format = PNG_FORMAT_RGBA;
  Rgba out{int(image.width), int(image.height), std::vector<unsigned char>(PNG_IMAGE_SIZE(image))};
  if (!png_image_finish_read(&image, nullptr, out.pixels.data(), 0, nullptr)) {
    png_image_free(&image);
    return std::nullopt;
  }
  return out;
}

double metric(const std::string& text, const std::string& name_and_labels) {
  std::istringstream in(text);
  std::string line;
  while (std::getline(in, line)) {
    if (line.rfind(name_and_labels + " ", 0) == 0)
      return std::stod(line.substr(name_and_labels.size() + 1));
  }
  return -1.0;
}

}  // namespace litstream::itest
