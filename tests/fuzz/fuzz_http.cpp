// libFuzzer target: raw bytes -> Beast request parser with the server's limits -> route ->
// the origin and rate checks of one connection -> the REST handler (no sockets; the render
// thread is not started, so frame requests queue and then get 503). Requests may be
// pipelined. The peer is a trusted proxy (X-Forwarded-For in open mode, Forwarded in admin
// mode), so the forwarded headers name the client. Checked: every request gets one response
// that serialises; a refused request (status >= 400) leaves the room's parameters unchanged;
// the client named is always an address, under either header's rules.
#include <boost/beast/http.hpp>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <optional>
#include <sstream>

#include "net/api.hpp"
#include "net/client_address.hpp"
#include "net/http_types.hpp"
#include "net/request_client.hpp"
#include "net/request_guard.hpp"
#include "net/routes.hpp"
#include "net/server_state.hpp"
#include "stream/room.hpp"

using namespace litstream;
using namespace litstream::net;

namespace {

ServeConfig fuzz_config() {
  ServeConfig c;
  c.web_root = LITSTREAM_SOURCE_DIR "/web_client";
  c.shader_dir = LITSTREAM_SOURCE_DIR "/shaders";
  c.texture_dir = LITSTREAM_SOURCE_DIR "/textures";
  c.origins = OriginPolicy({"https://lecture.example", "null"});
  c.patch_rate = 3;  // low, so that pipelined changes reach the limit
  c.trusted_proxies = TrustedProxies({"192.0.2.0/24", "2001:db8::/32"});
  return c;
}

ServerState& open_server() {
  static ServerState state(fuzz_config());
  return state;
}

// In admin mode (token "fuzz-admin"): the teacher's actions, tokens, locks.
ServerState& admin_server() {
  static ServerState state([] {
    ServeConfig c = fuzz_config();
    c.admin_token = stream::hash_token("fuzz-admin");
    c.trusted_proxies = TrustedProxies({"192.0.2.0/24", "2001:db8::/32"}, ProxyHeader::Forwarded);
    return c;
  }());
  return state;
}

// Requests with a token, and the teacher's paths, go to the server in admin mode.
ServerState& server_for(const Route& r, const Request& req) {
  const bool teacher = r.resource == Resource::Class || r.resource == Resource::ClassShader ||
                       r.resource == Resource::RoomLock ||
                       req.count(http::field::authorization) > 0;
  return teacher ? admin_server() : open_server();
}

// The status HttpSession answers for a parser error, or 0 when it just closes.
int refusal_status(beast::error_code ec) {
  if (ec == http::error::header_limit) return 431;
  if (ec == http::error::body_limit) return 413;
  if (ec.category() == http::make_error_code(http::error::bad_target).category()) return 400;
  return 0;
}

const asio::ip::address kProxy = asio::ip::make_address("192.0.2.1");

// The client under both headers' rules: always an address (the proxy's when unreadable).
void check_client(const Request& req) {
  for (const auto header : {ProxyHeader::XForwardedFor, ProxyHeader::Forwarded}) {
    const TrustedProxies proxies({"192.0.2.0/24", "2001:db8::/32"}, header);
    std::vector<std::string_view> lines;
    const auto [first, last] = header == ProxyHeader::Forwarded
                                   ? req.equal_range(http::field::forwarded)
                                   : req.equal_range("X-Forwarded-For");
    for (auto it = first; it != last; ++it)
      lines.emplace_back(it->value().data(), it->value().size());
    const ClientAddress c = resolve_client(proxies, kProxy, lines);
    boost::system::error_code ec;
    (void)asio::ip::make_address(c.address, ec);
    if (ec) __builtin_trap();
    if (c.source != ClientAddress::Source::Forwarded && c.address != "192.0.2.1") __builtin_trap();
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  asio::const_buffer in(data, size);
  const ServeConfig& limits = open_server().config();         // the same in both
  RateLimiter limiter(limits.patch_rate, limits.patch_rate);  // one connection
  for (int n = 0; n < 4 && in.size() > 0; ++n) {              // up to four pipelined requests
    http::request_parser<http::string_body> parser;
    parser.header_limit(static_cast<std::uint32_t>(limits.header_limit));
    parser.body_limit(limits.body_limit);
    parser.eager(true);
    beast::error_code ec;
    while (in.size() > 0 && !parser.is_done()) {
      const std::size_t used = parser.put(in, ec);
      in += used;
      if (ec || used == 0) break;
    }
    if (ec == http::error::need_more || (!ec && !parser.is_done())) {
      ec = {};
      parser.put_eof(ec);
    }
    if (ec || !parser.is_done()) {
      (void)refusal_status(ec);
      return 0;
    }
    Request req = parser.release();
    const Route r = route(std::string_view(req.target().data(), req.target().size()));
    ServerState& state = server_for(r, req);
    check_client(req);
    const ClientAddress client = request_client(state, kProxy, req);
    std::uint64_t version_before = 0;
    if (auto room = state.find_room(r.room)) version_before = room->state()->version;
    const bool has_room = version_before != 0;
    auto out = std::make_shared<std::optional<Response>>();
    GuardResult guard = guard_request(state, r, req, limiter, client);
    if (guard.answer) {
      *out = std::move(*guard.answer);
    } else {
      handle_request(
          state, r, std::move(req),
          [out, cors = guard.cors_origin](Response&& res) {
            add_cors_headers(res, cors);
            *out = std::move(res);
          },
          client.address);
    }
    if (!*out) {
      // Only a frame request (JPEG or PNG) may answer later: it is queued for the render
      // thread, which is off here.
      if (r.resource != Resource::Frame && r.resource != Resource::FramePng) __builtin_trap();
      continue;
    }
    Response& res = **out;
    std::ostringstream wire;
    wire << res;
    if (wire.str().empty()) __builtin_trap();
    if (res.result_int() >= 400 && has_room) {
      auto room = state.find_room(r.room);
      if (!room || room->state()->version != version_before) __builtin_trap();  // half-applied
    }
  }
  return 0;
}
