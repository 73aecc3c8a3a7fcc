// One MJPEG viewer (GET /stream.mjpg): a multipart/x-mixed-replace response whose parts are
// the room's JPEG frames; works in a plain <img>. One pending frame, latest wins (net/outbox.hpp).
#pragma once

#include <array>
#include <memory>
#include <optional>
#include <string>

#include "net/client_address.hpp"
#include "net/http_types.hpp"
#include "net/outbox.hpp"
#include "net/server_state.hpp"
#include "net/viewer_link.hpp"
#include "stream/link_meter.hpp"
#include "stream/subscriber.hpp"

namespace litstream::net {

class MjpegSession : public std::enable_shared_from_this<MjpegSession>,
                     public stream::Subscriber,
                     public Closable {
 public:
  // `client`: resolved from the request (net/request_client.hpp).
  MjpegSession(beast::tcp_stream&& stream, ServerState& state, std::shared_ptr<stream::Room> room,
               ClientAddress client);
  ~MjpegSession() override;
  // On the connection's strand; `max_kbps`: the client's cap (?max_kbps=, read_max_kbps).
  void run(const Request& req, std::optional<double> max_kbps = std::nullopt);

  stream::Tier frame_tier(stream::FrameRole role) const override { return link_.frame_tier(role); }
  void on_frame(stream::FramePtr frame) override;
  void on_params(stream::ParamsStatePtr) override {}
  void on_room_closed() override;  // the room was deleted: end the stream
  void shutdown() override;
  std::optional<stream::ViewerReport> report() const override;  // no round trip: no pings

 private:
  void on_header(beast::error_code ec, std::size_t);
  void watch_peer();       // a read that ends when the client goes away
  void pump();             // strand, the outbox's chain held: the next frame, if any
  void pump_within_cap();  // strand: pump() once the client's cap allows
  void on_write(beast::error_code ec, std::size_t bytes);
  void finish();

  beast::tcp_stream stream_;
  asio::any_io_executor strand_;
  ServerState& state_;
  std::shared_ptr<stream::Room> room_;
  http::response<http::empty_body> header_;  // the answer's header, written once
  std::optional<http::response_serializer<http::empty_body>> header_writer_;
  std::string part_header_;
  std::array<char, 512> discard_{};
  std::string peer_;    // for the log: address:port, or the client and the proxy it came via
  std::string client_;  // the client's address (after a trusted proxy's header)
  // frames written and dropped, read anywhere
  stream::LinkMeter meter_;

  enum class Lane { Frame };
  using FrameOutbox = Outbox<stream::FramePtr, Lane>;
  FrameOutbox outbox_{1};  // the header's write holds its chain at first
  ViewerLink link_;        // its quality tier and cap (net/viewer_link.hpp)
  asio::steady_timer cap_timer_;

  stream::FramePtr sending_;  // strand only
  bool finished_ = false;
  bool counted_ = false;
};

// ?max_kbps= of an MJPEG request into `kbps` (left empty when absent); the error to answer
// (400) when it is there but no number in protocol::kMinKbps..kMaxKbps.
std::optional<std::string> read_max_kbps(std::string_view query, std::optional<double>& kbps);

}  // namespace litstream::net
