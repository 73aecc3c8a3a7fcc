// Blocking HTTP requests (see http_request.hpp).
#include "bench/http_request.hpp"

#include <boost/asio/io_context.hpp>
#include <boost/asio/ip/tcp.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/http.hpp>

namespace litstream::bench {

namespace asio = boost::asio;
namespace beast = boost::beast;
namespace http = beast::http;

HttpReply http_request(std::uint16_t port, const HttpCall& call,
                       std::chrono::milliseconds timeout) {
  asio::io_context ioc;
  beast::tcp_stream stream(ioc);
  HttpReply reply;
  http::request<http::string_body> req{http::string_to_verb(call.method), call.target, 11};
  req.set(http::field::host, "127.0.0.1");
  if (!call.bearer_token.empty())
    req.set(http::field::authorization, "Bearer " + call.bearer_token);
  if (!call.json_body.empty()) {
    req.set(http::field::content_type, "application/json");
    req.body() = call.json_body;
  }
  req.prepare_payload();
  http::response<http::string_body> res;
  beast::flat_buffer buffer;
  stream.expires_after(timeout);
  stream.async_connect(asio::ip::tcp::endpoint(asio::ip::make_address("127.0.0.1"), port),
                       [&](beast::error_code ec) {
                         if (ec) return;
                         http::async_write(stream, req, [&](beast::error_code e, std::size_t) {
                           if (e) return;
                           http::async_read(stream, buffer, res,
                                            [&](beast::error_code e2, std::size_t) {
                                              if (e2) return;
                                              reply.status = int(res.result_int());
                                              reply.body = res.body();
                                            });
                         });
                       });
  ioc.run();
  return reply;
}

}  // namespace litstream::bench
