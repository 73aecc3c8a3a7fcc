// Server-wide counters and histograms, lock-free to update, rendered as Prometheus text
// (GET /metrics). One instance, owned by the server and passed by reference.
#pragma once

#include <array>
#include <atomic>
#include <cstdint>
#include <string>

namespace litstream::stream {

// Fixed buckets (seconds); observe() is lock-free.
class Histogram {
 public:
  static constexpr std::array<double, 12> kBounds{0.0005, 0.001, 0.002, 0.004, 0.008, 0.016,
                                                  0.032,  0.064, 0.128, 0.256, 0.512, 1.024};
  void observe(double seconds);
  void write(std::string& out, const std::string& name, const std::string& help) const;

 private:
  std::array<std::atomic<std::uint64_t>, kBounds.size() + 1> counts_{};
  std::atomic<std::uint64_t> sum_ns_{0};
};

enum class DropReason { Superseded, Stale, Error, kCount };
enum class Refusal {
  MaxRooms,
  MaxViewers,
  Busy,
  MaxViewersPerRoom,
  Unauthorized,
  Forbidden,
  CrossOrigin,   // a page of another origin, not allowed by --allow-origin
  RateLimited,   // over --patch-rate on one connection
  AuthSlowdown,  // a token tried too soon after wrong ones from the same address
  Locked,        // a change to a room the teacher locked
  kCount
};
// Why a frame failed to render (labels of litstream_render_failures_total).
enum class RenderFailureCause { Params, Renderer, ContextLost, kCount };

struct Metrics {
  std::atomic<std::uint64_t> frames_rendered{0};
  std::atomic<std::uint64_t> frames_encoded{0};
  std::atomic<std::uint64_t> frames_sent_ws{0};
  std::atomic<std::uint64_t> frames_sent_mjpeg{0};
  std::array<std::atomic<std::uint64_t>, static_cast<int>(DropReason::kCount)> dropped{};
  std::array<std::atomic<std::uint64_t>, static_cast<int>(Refusal::kCount)> refused{};
  std::atomic<std::uint64_t> frame_states{0};       // built, for browser-mode viewers
  std::atomic<std::uint64_t> frame_states_sent{0};  // written to viewers
  std::atomic<std::uint64_t> snapshots{0};
  std::atomic<std::uint64_t> bytes_sent{0};
  std::atomic<std::uint64_t> params_changes{0};
  std::atomic<std::uint64_t> http_requests{0};
  std::atomic<std::uint64_t> proxy_header_unreadable{0};  // a trusted proxy's, peer used instead
  std::atomic<std::int64_t> viewers_ws{0};
  std::atomic<std::int64_t> viewers_mjpeg{0};
  std::atomic<std::int64_t> rooms{0};
  std::atomic<std::int64_t> frame_budget{0};     // configured total fps, 0: none
  std::atomic<std::int64_t> rooms_throttled{0};  // rooms held below their fps by the budget
  std::array<std::atomic<std::uint64_t>, static_cast<int>(RenderFailureCause::kCount)>
      render_failures{};
  std::atomic<std::uint64_t> render_recoveries{0};         // renderer rebuilt after a failure
  std::atomic<std::uint64_t> render_recreate_failures{0};  // rebuilds that failed
  std::atomic<std::int64_t> renderer_failing{0};           // 1 while no frame renders
  std::atomic<std::int64_t> rooms_render_failing{0};       // rooms whose latest frame failed
  std::atomic<std::uint64_t> viewers_unresponsive{0};      // WebSockets closed for missed pongs
  Histogram render_seconds;
  Histogram encode_seconds;      // every tier of a frame together
  Histogram viewer_rtt_seconds;  // WebSocket ping to pong, every viewer
  // Per quality tier (stream/tier.hpp): JPEGs encoded and their encode time (downscale included).
  std::array<std::atomic<std::uint64_t>, 3> tier_frames{};
  std::array<std::atomic<std::uint64_t>, 3> tier_encode_ns{};

  void drop(DropReason r) { dropped[static_cast<int>(r)].fetch_add(1, std::memory_order_relaxed); }
  void refuse(Refusal r) { refused[static_cast<int>(r)].fetch_add(1, std::memory_order_relaxed); }
  void render_failed(RenderFailureCause c) {
    render_failures[static_cast<int>(c)].fetch_add(1, std::memory_order_relaxed);
  }
  std::string prometheus() const;
};

}  // namespace litstream::stream
