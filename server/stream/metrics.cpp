#include "stream/metrics.hpp"

#include <cstdio>

namespace litstream::stream {

void Histogram::observe(double seconds) {
  std::size_t i = 0;
  while (i < kBounds.size() && seconds > kBounds[i]) ++i;
  counts_[i].fetch_add(1, std::memory_order_relaxed);
  sum_ns_.fetch_add(static_cast<std::uint64_t>(seconds * 1e9), std::memory_order_relaxed);
}

namespace {

void line(std::string& out, const char* fmt, auto... args) {
  if constexpr (sizeof...(args) == 0) {
    out.append(fmt);  // no arguments: no format to apply (and no non-literal format string)
  } else {
    char buf[1024];
    const int n = std::snprintf(buf, sizeof buf, fmt, args...);
    if (n > 0) out.append(buf, static_cast<std::size_t>(n < int(sizeof buf) ? n : sizeof buf - 1));
  }
}

unsigned long long u(std::uint64_t v) { return static_cast<unsigned long long>(v); }

void counter(std::string& out, const char* name, const char* help, std::uint64_t v) {
  line(out, "# HELP %s %s\n# TYPE %s counter\n%s %llu\n", name, help, name, name, u(v));
}

void gauge(std::string& out, const char* name, const char* help, std::int64_t v) {
  line(out, "# HELP %s %s\n# TYPE %s gauge\n%s %lld\n", name, help, name, name,
       static_cast<long long>(v));
}

// JPEGs and encode time per quality tier (full, lighter, small: stream/tier.hpp).
void write_tiers(std::string& out, const std::array<std::atomic<std::uint64_t>, 3>& frames,
                 const std::array<std::atomic<std::uint64_t>, 3>& ns) {
  static constexpr const char* kNames[] = {"full", "lighter", "small"};
  line(out,
       "# HELP litstream_tier_frames_encoded_total JPEGs encoded per quality tier.\n"
       "# TYPE litstream_tier_frames_encoded_total counter\n");
  for (int i = 0; i < 3; ++i)
    line(out, "litstream_tier_frames_encoded_total{tier=\"%s\"} %llu\n", kNames[i],
         u(frames[i].load(std::memory_order_relaxed)));
  line(out,
       "# HELP litstream_tier_encode_seconds_total Encode time per quality tier.\n"
       "# TYPE litstream_tier_encode_seconds_total counter\n");
  for (int i = 0; i < 3; ++i)
    line(out, "litstream_tier_encode_seconds_total{tier=\"%s\"} %.9f\n", kNames[i],
         static_cast<double>(ns[i].load(std::memory_order_relaxed)) / 1e9);
}

}  // namespace

void Histogram::write(std::string& out, const std::string& name, const std::string& help) const {
  line(out, "# HELP %s %s\n# TYPE %s histogram\n", name.c_str(), help.c_str(), name.c_str());
  std::uint64_t cumulative = 0;
  for (std::size_t i = 0; i < kBounds.size(); ++i) {
    cumulative += counts_[i].load(std::memory_order_relaxed);
    line(out, "%s_bucket{le=\"%g\"} %llu\n", name.c_str(), kBounds[i], u(cumulative));
  }
  cumulative += counts_[kBounds.size()].load(std::memory_order_relaxed);
  line(out, "%s_bucket{le=\"+Inf\"} %llu\n", name.c_str(), u(cumulative));
  line(out, "%s_sum %.9f\n%s_count %llu\n", name.c_str(),
       static_cast<double>(sum_ns_.load(std::memory_order_relaxed)) / 1e9, name.c_str(),
       u(cumulative));
}

std::string Metrics::prometheus() const {
  std::string out;
  out.reserve(4096);
  const auto get = [](const auto& a) { return a.load(std::memory_order_relaxed); };
  counter(out, "litstream_frames_rendered_total",
          "Frames drawn by the render threads (live and snapshots).", get(frames_rendered));
  counter(out, "litstream_frames_encoded_total", "Frames encoded to JPEG.", get(frames_encoded));
  line(out,
       "# HELP litstream_frames_sent_total Frames written to viewers.\n"
       "# TYPE litstream_frames_sent_total counter\n"
       "litstream_frames_sent_total{transport=\"ws\"} %llu\n"
       "litstream_frames_sent_total{transport=\"mjpeg\"} %llu\n",
       u(get(frames_sent_ws)), u(get(frames_sent_mjpeg)));
  line(out,
       "# HELP litstream_frames_dropped_total Frames not sent, by reason.\n"
       "# TYPE litstream_frames_dropped_total counter\n"
       "litstream_frames_dropped_total{reason=\"superseded\"} %llu\n"
       "litstream_frames_dropped_total{reason=\"stale\"} %llu\n"
       "litstream_frames_dropped_total{reason=\"error\"} %llu\n",
       u(get(dropped[0])), u(get(dropped[1])), u(get(dropped[2])));
  line(out,
       "# HELP litstream_refused_total Requests refused by a limit.\n"
       "# TYPE litstream_refused_total counter\n"
       "litstream_refused_total{limit=\"max_rooms\"} %llu\n"
       "litstream_refused_total{limit=\"max_viewers\"} %llu\n"
       "litstream_refused_total{limit=\"busy\"} %llu\n"
       "litstream_refused_total{limit=\"max_viewers_per_room\"} %llu\n"
       "litstream_refused_total{limit=\"unauthorized\"} %llu\n"
       "litstream_refused_total{limit=\"forbidden\"} %llu\n"
       "litstream_refused_total{limit=\"cross_origin\"} %llu\n"
       "litstream_refused_total{limit=\"rate_limited\"} %llu\n"
       "litstream_refused_total{limit=\"auth_slowdown\"} %llu\n"
       "litstream_refused_total{limit=\"locked\"} %llu\n",
       u(get(refused[0])), u(get(refused[1])), u(get(refused[2])), u(get(refused[3])),
       u(get(refused[4])), u(get(refused[5])), u(get(refused[6])), u(get(refused[7])),
       u(get(refused[8])), u(get(refused[9])));
  counter(out, "litstream_frame_states_total",
          "Frame states built for browser-mode viewers (one per frame, shared).",
          get(frame_states));
  counter(out, "litstream_frame_states_sent_total", "Frame states written to viewers.",
          get(frame_states_sent));
  counter(out, "litstream_snapshots_total", "Single frames served (frame.jpg).", get(snapshots));
  counter(out, "litstream_bytes_sent_total", "JPEG and frame-state bytes written to viewers.",
          get(bytes_sent));
  counter(out, "litstream_params_changes_total", "Accepted parameter changes.",
          get(params_changes));
  counter(out, "litstream_http_requests_total", "HTTP requests read.", get(http_requests));
  counter(out, "litstream_proxy_header_unreadable_total",
          "Requests from a trusted proxy whose client header could not be read (the proxy's "
          "address stood in).",
          get(proxy_header_unreadable));
  line(out,
       "# HELP litstream_viewers Connected viewers.\n# TYPE litstream_viewers gauge\n"
       "litstream_viewers{transport=\"ws\"} %lld\nlitstream_viewers{transport=\"mjpeg\"} %lld\n",
       static_cast<long long>(get(viewers_ws)), static_cast<long long>(get(viewers_mjpeg)));
  gauge(out, "litstream_rooms", "Rooms that exist.", get(rooms));
  gauge(out, "litstream_frame_budget_fps", "Total frame budget, all rooms (0: none).",
        get(frame_budget));
  gauge(out, "litstream_rooms_throttled", "Rooms held below their fps by the frame budget.",
        get(rooms_throttled));
  line(out,
       "# HELP litstream_render_failures_total Frames that failed to render, by cause.\n"
       "# TYPE litstream_render_failures_total counter\n"
       "litstream_render_failures_total{cause=\"params\"} %llu\n"
       "litstream_render_failures_total{cause=\"renderer\"} %llu\n"
       "litstream_render_failures_total{cause=\"context_lost\"} %llu\n",
       u(get(render_failures[0])), u(get(render_failures[1])), u(get(render_failures[2])));
  counter(out, "litstream_render_recoveries_total",
          "Renderer (EGL context and GL objects) rebuilt after a failure.", get(render_recoveries));
  counter(out, "litstream_render_recreate_failures_total", "Rebuilds of the renderer that failed.",
          get(render_recreate_failures));
  gauge(out, "litstream_renderer_failing",
        "1 while the renderer fails every frame or is being rebuilt.", get(renderer_failing));
  gauge(out, "litstream_rooms_render_failing", "Rooms whose latest frame failed to render.",
        get(rooms_render_failing));
  counter(out, "litstream_viewers_unresponsive_total",
          "WebSocket viewers closed because they missed 3 pongs in a row.",
          get(viewers_unresponsive));
  render_seconds.write(out, "litstream_render_seconds", "Render and readback time per frame.");
  encode_seconds.write(out, "litstream_encode_seconds", "JPEG encode time per frame.");
  viewer_rtt_seconds.write(out, "litstream_viewer_rtt_seconds",
                           "Round trip of a WebSocket viewer's ping to its pong.");
  write_tiers(out, tier_frames, tier_encode_ns);
  return out;
}

}  // namespace litstream::stream
