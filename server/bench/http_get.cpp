// Blocking HTTP GET (see http_get.hpp).
#include "bench/http_get.hpp"

#include <boost/asio/io_context.hpp>
#include <boost/asio/ip/tcp.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/http.hpp>

namespace litstream::bench {

namespace asio = boost::asio;
namespace beast = boost::beast;
namespace http = beast::http;

HttpReply http_get(std::uint16_t port, const std::string& target,
                   std::chrono::milliseconds timeout) {
  asio::io_context ioc;
  beast::tcp_stream stream(ioc);
  HttpReply reply;
  http::request<http::empty_body> req{http::verb::get, target, 11};
  req.set(http::field::host, "127.0.0.1");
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
