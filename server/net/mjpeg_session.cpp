#include "net/mjpeg_session.hpp"

#include <array>
#include <charconv>

#include "log.hpp"
#include "net/request_client.hpp"
#include "net/responses.hpp"
#include "net/routes.hpp"
#include "protocol/client_messages.hpp"
#include "stream/room.hpp"

namespace litstream::net {

namespace {
constexpr std::string_view kBoundary = "litstreamframe";
constexpr auto kWriteTimeout = std::chrono::seconds(60);
}  // namespace

MjpegSession::MjpegSession(beast::tcp_stream&& stream, ServerState& state,
                           std::shared_ptr<stream::Room> room, ClientAddress client)
    : stream_(std::move(stream)), strand_(stream_.get_executor()), state_(state),
      room_(std::move(room)), client_(client.address), cap_timer_(strand_) {
  beast::error_code ec;
  const auto ep = stream_.socket().remote_endpoint(ec);
  peer_ = ec ? client_ : client_label(client, ep);
  keep_unsent_small(stream_.socket().native_handle());
}

MjpegSession::~MjpegSession() {
  if (counted_) state_.metrics().viewers_mjpeg.fetch_sub(1);
  state_.remove_viewer(*room_);
  state_.remove_session(this);
}

void MjpegSession::run(const Request& req, std::optional<double> max_kbps) {
  link_.choose(max_kbps, false);
  // The answer's header only: the parts follow for as long as the viewer stays, and the end
  // of the connection ends the stream (no length, no chunking).
  header_.result(http::status::ok);
  header_.version(req.version());
  header_.set(http::field::content_type,
              "multipart/x-mixed-replace; boundary=" + std::string(kBoundary));
  header_.set(http::field::cache_control, "no-cache, no-store, must-revalidate");
  header_.set(http::field::pragma, "no-cache");
  header_.keep_alive(false);
  set_common_headers(header_);
  header_writer_.emplace(header_);
  stream_.expires_after(kWriteTimeout);
  http::async_write_header(stream_, *header_writer_,
                           beast::bind_front_handler(&MjpegSession::on_header, shared_from_this()));
}

void MjpegSession::on_header(beast::error_code ec, std::size_t) {
  if (ec || finished_) return finish();  // finished: the server stopped during the header's write
  counted_ = true;
  state_.metrics().viewers_mjpeg.fetch_add(1);
  log::info("mjpeg", "viewer " + peer_ + " joined room " + room_->name());
  watch_peer();
  room_->subscribe(shared_from_this());
  pump();  // the header's write is done: the chain passes on to the frames
}

void MjpegSession::watch_peer() {
  // Straight on the socket, outside tcp_stream's timer: it waits as long as the viewer stays.
  stream_.socket().async_read_some(
      asio::buffer(discard_), [self = shared_from_this()](beast::error_code ec, std::size_t) {
        if (ec) {
          beast::error_code ignored;
          self->stream_.socket().shutdown(tcp::socket::shutdown_both, ignored);
          self->stream_.socket().close(ignored);
          return self->finish();
        }
        self->watch_peer();
      });
}

void MjpegSession::on_frame(stream::FramePtr frame) {
  const stream::FramePtr offered = frame;
  const auto put = outbox_.put(Lane::Frame, std::move(frame));
  if (put.superseded) {
    state_.metrics().drop(stream::DropReason::Superseded);
    meter_.dropped();
  }
  link_.offered(*offered, put.superseded);
  if (put.pump) asio::post(strand_, [self = shared_from_this()] { self->pump(); });
}

void MjpegSession::pump() {
  auto next = outbox_.take();
  if (next.step != FrameOutbox::Step::Write) return;  // nothing waits, or the stream ended
  sending_ = link_.pick(next.message);                // its tier of the picture, chosen now
  link_.writing();
  part_header_ =
      "--" + std::string(kBoundary) +
      "\r\nContent-Type: image/jpeg\r\nContent-Length: " + std::to_string(sending_->image.size()) +
      "\r\nX-Litstream-Seq: " + std::to_string(sending_->seq) +
      "\r\nX-Litstream-Version: " + std::to_string(sending_->version) +
      "\r\nX-Litstream-Tier: " + std::string(stream::tier_name(sending_->tier)) + "\r\n\r\n";
  static constexpr std::string_view crlf = "\r\n";
  const std::array<asio::const_buffer, 3> buffers{asio::buffer(part_header_),
                                                  asio::buffer(sending_->image),
                                                  asio::buffer(crlf.data(), crlf.size())};
  stream_.expires_after(kWriteTimeout);
  asio::async_write(stream_, buffers,
                    beast::bind_front_handler(&MjpegSession::on_write, shared_from_this()));
}

void MjpegSession::on_write(beast::error_code ec, std::size_t) {
  if (ec) {
    sending_.reset();
    return finish();
  }
  state_.metrics().frames_sent_mjpeg.fetch_add(1, std::memory_order_relaxed);
  state_.metrics().bytes_sent.fetch_add(sending_->image.size(), std::memory_order_relaxed);
  meter_.sent(sending_->image.size());
  link_.sent(sending_->image.size());
  sending_.reset();
  pump_within_cap();
}

void MjpegSession::pump_within_cap() {
  after_cap(link_, cap_timer_, [self = shared_from_this()] { self->pump(); });
}

void MjpegSession::shutdown() {
  asio::post(strand_, [self = shared_from_this()] {
    self->outbox_.close();
    beast::error_code ignored;
    self->stream_.socket().shutdown(tcp::socket::shutdown_both, ignored);
    self->stream_.socket().close(ignored);
    self->finish();
  });
}

std::optional<stream::ViewerReport> MjpegSession::report() const {
  auto r = meter_.report(stream::ViewerKind::Mjpeg);
  r.tier = std::string(stream::tier_name(link_.tier()));
  r.client = client_;
  return r;
}

void MjpegSession::on_room_closed() {
  log::info("mjpeg", "room " + room_->name() + " deleted: ending the stream of " + peer_);
  shutdown();
}

void MjpegSession::finish() {
  if (finished_) return;
  finished_ = true;
  outbox_.close();
  cap_timer_.cancel();
  room_->unsubscribe(this);
  if (counted_) log::info("mjpeg", "viewer " + peer_ + " left room " + room_->name());
}

std::optional<std::string> read_max_kbps(std::string_view query, std::optional<double>& kbps) {
  const auto v = query_value(query, "max_kbps");
  if (!v) return std::nullopt;
  std::string decoded;
  double value = 0.0;
  const bool number = percent_decode(*v, decoded) && !decoded.empty() &&
                      std::from_chars(decoded.data(), decoded.data() + decoded.size(), value).ptr ==
                          decoded.data() + decoded.size();
  if (auto e = protocol::check_max_kbps(number ? value : -1.0))
    return "max_kbps must be a number of kbit/s from " + std::to_string(int(protocol::kMinKbps)) +
           " to " + std::to_string(int(protocol::kMaxKbps)) + ", got '" + *v + "'";
  kbps = value;
  return std::nullopt;
}

}  // namespace litstream::net
