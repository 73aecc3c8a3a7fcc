#include "net/http_session.hpp"

#include "log.hpp"
#include "net/mjpeg_session.hpp"
#include "net/request_client.hpp"
#include "net/request_guard.hpp"
#include "net/responses.hpp"
#include "net/room_listing.hpp"
#include "net/teacher_session.hpp"
#include "net/websocket_session.hpp"

namespace litstream::net {

namespace {
// A request the parser refused: its version and keep-alive are unknown, so HTTP/1.1 and close.
constexpr ReplyTo kUnreadRequest{11, false};
}  // namespace

HttpSession::HttpSession(tcp::socket&& socket, ServerState& state)
    : stream_(std::move(socket)), strand_(stream_.get_executor()), state_(state),
      limiter_(state.config().patch_rate, state.config().patch_rate) {
  beast::error_code ec;
  const auto ep = stream_.socket().remote_endpoint(ec);
  if (!ec) peer_ = ep;
}

HttpSession::~HttpSession() { state_.remove_session(this); }

void HttpSession::run() {
  asio::dispatch(strand_, [self = shared_from_this()] { self->do_read(); });
}

void HttpSession::shutdown() {
  asio::post(strand_, [self = shared_from_this()] {
    if (self->detached_) return;
    beast::error_code ec;
    self->stream_.socket().shutdown(tcp::socket::shutdown_both, ec);
    self->stream_.close();
  });
}

void HttpSession::do_read() {
  if (state_.stopping()) return linger_close();
  parser_.emplace();
  parser_->header_limit(static_cast<std::uint32_t>(state_.config().header_limit));
  parser_->body_limit(state_.config().body_limit);
  stream_.expires_after(std::chrono::seconds(state_.config().http_idle_timeout_s));
  http::async_read(stream_, buffer_, *parser_,
                   beast::bind_front_handler(&HttpSession::on_read, shared_from_this()));
}

void HttpSession::on_read(beast::error_code ec, std::size_t) {
  if (ec == http::error::end_of_stream) return linger_close();
  if (ec) {
    std::optional<Response> res;
    if (ec == http::error::header_limit)
      res = json_error(kUnreadRequest, http::status::request_header_fields_too_large,
                       "request headers over " + std::to_string(state_.config().header_limit) +
                           " bytes");
    else if (ec == http::error::body_limit)
      res =
          json_error(kUnreadRequest, http::status::payload_too_large,
                     "request body over " + std::to_string(state_.config().body_limit) + " bytes");
    else if (ec.category() == http::make_error_code(http::error::bad_target).category())
      res = json_error(kUnreadRequest, http::status::bad_request,
                       "malformed HTTP request: " + ec.message());
    if (!res) {
      if (ec != beast::error::timeout && ec != asio::error::operation_aborted &&
          ec != asio::error::connection_reset && ec != asio::error::eof)
        log::debug("http", "read: " + ec.message());
      return linger_close();
    }
    log::debug("http", "refused a request: " + ec.message());
    return write(std::make_shared<Response>(std::move(*res)));
  }
  state_.metrics().http_requests.fetch_add(1, std::memory_order_relaxed);
  dispatch(parser_->release());
}

void HttpSession::dispatch(Request&& req) {
  const Route r = route(std::string_view(req.target().data(), req.target().size()));
  ClientAddress client = request_client(state_, peer_.address(), req);
  GuardResult guard = guard_request(state_, r, req, limiter_, client);
  if (guard.answer) return write(std::make_shared<Response>(std::move(*guard.answer)));
  if (r.resource == Resource::ClassStream && websocket::is_upgrade(req))
    return open_teacher(std::move(req), r, std::move(client));
  const bool streaming = (r.resource == Resource::WebSocket && websocket::is_upgrade(req)) ||
                         (r.resource == Resource::Mjpeg && req.method() == http::verb::get);
  if (!streaming) {
    return handle_request(
        state_, r, std::move(req),
        [self = shared_from_this(), cors = std::move(guard.cors_origin)](Response&& res) {
          add_cors_headers(res, cors);
          self->send(std::move(res));
        },
        client.address);
  }
  std::optional<Response> err;
  auto room = room_for(state_, r, req, err);
  if (!room) return write(std::make_shared<Response>(std::move(*err)));
  std::optional<double> max_kbps;  // an MJPEG viewer's cap
  if (r.resource == Resource::Mjpeg)
    if (auto bad = read_max_kbps(r.query, max_kbps))
      return write(
          std::make_shared<Response>(json_error(reply_to(req), http::status::bad_request, *bad)));
  if (state_.stopping()) {
    return write(std::make_shared<Response>(json_error(
        ReplyTo{req.version(), false}, http::status::service_unavailable, "shutting down")));
  }
  if (const auto admit = state_.try_add_viewer(*room); admit != ServerState::Admit::Ok) {
    const bool room_full = admit == ServerState::Admit::RoomFull;
    Response res =
        json_error(reply_to(req), http::status::service_unavailable,
                   room_full ? "room '" + room->name() + "' has its maximum of " +
                                   std::to_string(state_.config().max_viewers_per_room) + " viewers"
                             : "the server has its maximum of " +
                                   std::to_string(state_.config().max_viewers) + " viewers");
    res.set(http::field::retry_after, "5");
    return write(std::make_shared<Response>(std::move(res)));
  }
  detached_ = true;
  stream_.expires_never();
  if (r.resource == Resource::WebSocket) {
    auto ws = std::make_shared<WebsocketSession>(stream_.release_socket(), state_, std::move(room),
                                                 std::move(client));
    state_.add_session(ws);
    ws->run(std::move(req));
  } else {
    auto mj = std::make_shared<MjpegSession>(std::move(stream_), state_, std::move(room),
                                             std::move(client));
    state_.add_session(mj);
    mj->run(req, max_kbps);
  }
}

// The teacher's grid: admin mode only; the admin token comes as the first message (a browser
// cannot set headers on a WebSocket).
void HttpSession::open_teacher(Request&& req, const Route& r, ClientAddress client) {
  const auto klass = class_query(r);
  std::optional<Response> refused;
  if (!klass) refused = json_error(reply_to(req), http::status::bad_request, class_rule());
  else if (!state_.admin_mode())
    refused = json_error(reply_to(req), http::status::forbidden,
                         "the teacher's grid needs admin mode: start the server with "
                         "LITSTREAM_ADMIN_TOKEN set (or --admin-token)");
  else if (state_.stopping())
    refused = json_error(ReplyTo{req.version(), false}, http::status::service_unavailable,
                         "shutting down");
  if (refused) return write(std::make_shared<Response>(std::move(*refused)));
  detached_ = true;
  stream_.expires_never();
  auto teacher = std::make_shared<TeacherSession>(stream_.release_socket(), state_, *klass,
                                                  std::move(client.address));
  state_.add_session(teacher);
  teacher->run(std::move(req));
}

void HttpSession::send(Response&& res) {
  asio::post(strand_, [self = shared_from_this(),
                       res = std::make_shared<Response>(std::move(res))] { self->write(res); });
}

void HttpSession::write(std::shared_ptr<Response> res) {
  const bool close = res->need_eof();
  set_common_headers(*res);  // here, once, so no answer of this session leaves without them
  writing_ = std::move(res);
  stream_.expires_after(std::chrono::seconds(30));
  http::async_write(stream_, *writing_,
                    beast::bind_front_handler(&HttpSession::on_write, shared_from_this(), close));
}

void HttpSession::on_write(bool close, beast::error_code ec, std::size_t) {
  writing_.reset();
  if (ec) return;
  if (close) return linger_close();
  do_read();
}

// Half-close, then read (and discard) what the peer still sends for a moment, so an unread
// request body does not turn the close into a reset that would lose our reply.
void HttpSession::linger_close() {
  beast::error_code ec;
  stream_.socket().shutdown(tcp::socket::shutdown_send, ec);
  if (ec) return;
  stream_.expires_after(std::chrono::seconds(2));
  auto self = shared_from_this();
  struct Drain {
    std::shared_ptr<HttpSession> s;
    void operator()(beast::error_code e, std::size_t) {
      if (e) {
        beast::error_code ignored;
        s->stream_.socket().close(ignored);
        return;
      }
      s->stream_.async_read_some(asio::buffer(s->drain_), std::move(*this));
    }
  };
  stream_.async_read_some(asio::buffer(drain_), Drain{self});
}

}  // namespace litstream::net
