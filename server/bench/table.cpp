// The bench's readable table (see report.hpp): one function per section, in the order run.
#include <cstdio>
#include <ostream>
#include <utility>

#include "bench/report.hpp"
#include "bench/targets.hpp"

namespace litstream::bench {

namespace {

// printf-formatted text to a stream.
class Lines {
 public:
  explicit Lines(std::ostream& out) : out_(out) {}

  template <class... A>
  void operator()(const char* format, A... a) {
    if constexpr (sizeof...(a) == 0) {
      out_ << format;  // no arguments: no format to apply (and no non-literal format string)
    } else {
      std::snprintf(line_, sizeof line_, format, a...);
      out_ << line_;
    }
  }

 private:
  std::ostream& out_;
  char line_[512];
};

// A section not run keeps its heading, then says so instead of an empty table.
bool skipped(const BenchResult& r, Lines& p, const char* section) {
  if (r.ran(section)) return false;
  p("   not run (--sections)\n\n");
  return true;
}

void print_header(const BenchResult& r, Lines& p) {
  p("litstream bench%s: %s; GL_RENDERER %s; LP_NUM_THREADS=%s\n", r.quick ? " --quick" : "",
    r.machine.c_str(), r.gl_renderer.empty() ? "(unknown)" : r.gl_renderer.c_str(),
    r.lp_num_threads.empty() ? "(unset)" : r.lp_num_threads.c_str());
  p("load average (1 min) %.2f at start, %.2f at end; %.0f s in all; window %.1f s per point\n\n",
    r.load_start, r.load_end, r.wall_seconds, r.seconds);
}

void print_bare(const BenchResult& r, Lines& p) {
  p("1. Bare loop: default scene, JPEG q80 4:2:0, one thread: render -> readback -> encode\n");
  if (skipped(r, p, "bare")) return;
  const bool split = !r.bare.empty() && r.bare.front().split;
  if (split)
    p("%-10s %6s %15s %15s %15s %15s %8s %7s %8s\n", "size", "frames", "draw med/p99",
      "readback med/p99", "encode med/p99", "total med/p99", "JPEG KiB", "fps", "CPU ms");
  else
    p("%-10s %6s %19s %15s %15s %8s %7s %8s\n", "size", "frames", "draw+readback m/p99",
      "encode med/p99", "total med/p99", "JPEG KiB", "fps", "CPU ms");
  for (const auto& b : r.bare) {
    if (split)
      p("%-10s %6d %7.2f/%7.2f %7.2f/%7.2f %7.2f/%7.2f %7.2f/%7.2f %8.1f %7.1f %8.2f\n",
        b.size.label().c_str(), b.frames, b.draw.median_ms, b.draw.p99_ms, b.readback.median_ms,
        b.readback.p99_ms, b.encode.median_ms, b.encode.p99_ms, b.total.median_ms, b.total.p99_ms,
        b.jpeg_bytes / 1024, b.fps, b.cpu_ms);
    else
      p("%-10s %6d %9.2f/%9.2f %7.2f/%7.2f %7.2f/%7.2f %8.1f %7.1f %8.2f\n", b.size.label().c_str(),
        b.frames, b.draw.median_ms, b.draw.p99_ms, b.encode.median_ms, b.encode.p99_ms,
        b.total.median_ms, b.total.p99_ms, b.jpeg_bytes / 1024, b.fps, b.cpu_ms);
  }
  p("   (CPU ms: process CPU time, llvmpipe threads included, per frame)\n\n");
}

void print_e2e(const BenchResult& r, Lines& p) {
  p("2. End to end: real server on loopback, one WebSocket viewer, stream.fps at the server "
    "maximum\n");
  if (skipped(r, p, "e2e")) return;
  p("%-10s %8s %8s %9s %7s %9s %11s\n", "size", "stream", "fps", "bare fps", "ratio", "JPEG KiB",
    "server CPU");
  for (const auto& e : r.e2e) {
    p("%-10s %8d %8.1f %9.1f %6.0f%% %9.1f %10.2fc\n", e.size.label().c_str(), e.fps_requested,
      e.fps, e.bare_fps, e.ratio * 100, e.jpeg_bytes / 1024, e.server_cpu);
    if (!e.error.empty()) p("   error: %s\n", e.error.c_str());
  }
  if (!r.ran("bare")) p("   (bare loop not run: no bare fps, no ratio)\n");
  p("   (server CPU in cores: CPU seconds per second of the server process, from "
    "/proc/PID/stat)\n\n");
}

void print_latency(const BenchResult& r, Lines& p) {
  const auto& l = r.latency;
  p("3. Latency: WebSocket params change -> first frame with its version at that viewer");
  if (r.ran("latency")) p(", %s / %d fps", l.size.label().c_str(), l.fps);
  p("\n");
  if (skipped(r, p, "latency")) return;
  p("   changes %d (lost %d): p50 %.1f ms, p95 %.1f ms, p99 %.1f ms (min %.1f, mean %.1f, max "
    "%.1f)\n",
    l.changes, l.lost, l.p50, l.p95, l.p99, l.min, l.mean, l.max);
  if (!l.error.empty()) p("   error: %s\n", l.error.c_str());
  p("\n");
}

void print_fanout(const BenchResult& r, Lines& p) {
  p("4. Fan-out: viewers of one room, 640x480 / 30 fps\n");
  if (skipped(r, p, "fanout")) return;
  const CrowdPoint* one = find_point(r.fanout, 1);
  p("%-8s %9s %8s %9s %11s %10s %9s %11s\n", "viewers", "connected", "min fps", "mean fps",
    "server CPU", "x 1 viewer", "RSS MiB", "bench CPU");
  for (const auto& f : r.fanout) {
    p("%-8d %9d %8.1f %9.1f %10.3fc %9.2fx %9.1f %10.3fc\n", f.count, f.connected, f.min_fps,
      f.mean_fps, f.server_cpu, one && one->server_cpu > 0 ? f.server_cpu / one->server_cpu : 0.0,
      f.rss_kib / 1024.0, f.client_cpu);
    if (!f.error.empty()) p("   error: %s\n", f.error.c_str());
  }
  p("\n");
}

void print_rooms(const BenchResult& r, Lines& p) {
  p("5. Rooms: one viewer each, 640x480 / 30 fps\n");
  if (!skipped(r, p, "rooms")) {
    p("%-8s %8s %9s %11s %9s %11s\n", "rooms", "min fps", "mean fps", "server CPU", "RSS MiB",
      "bench CPU");
    for (const auto& f : r.rooms) {
      p("%-8d %8.1f %9.1f %10.3fc %9.1f %10.3fc\n", f.count, f.min_fps, f.mean_fps, f.server_cpu,
        f.rss_kib / 1024.0, f.client_cpu);
      if (!f.error.empty()) p("   error: %s\n", f.error.c_str());
    }
    const BareResult& s = r.sphere_reference;
    p("   yardstick, same run: bare loop of one textured sphere at 640x480, %.1f fps, %.2f CPU ms "
      "per frame\n\n",
      s.fps, s.cpu_ms);
  }
  p("6. Idle (the rooms server after every viewer left)");
  if (!r.ran("rooms")) {
    p("\n   not run (--sections: part of rooms)\n");
    return;
  }
  p(": %.2f%% of a core over %.1f s, RSS %.1f MiB\n", r.idle.cpu_percent, r.idle.seconds,
    r.idle.rss_kib / 1024.0);
  if (!r.idle.error.empty()) p("   error: %s\n", r.idle.error.c_str());
}

void print_browser(const BenchResult& r, Lines& p) {
  p("\n7. Browser rendering: frame states instead of JPEGs (docs/browser-rendering.md), "
    "640x480 / 30 fps\n");
  if (skipped(r, p, "browser")) return;
  p("%-8s %8s %12s %12s %11s\n", "viewer", "fps", "bytes/frame", "KiB/s", "server CPU");
  for (const auto& v : r.browser.viewers) {
    p("%-8s %8.1f %12.0f %12.1f %10.4fc\n", v.mode.c_str(), v.fps, v.message_bytes,
      v.bytes_per_second / 1024, v.server_cpu);
    if (!v.error.empty()) p("   error: %s\n", v.error.c_str());
  }
  const CrowdPoint& c = r.browser.crowd;
  p("   %d browser viewers of one room: %d connected, lowest %.1f, mean %.1f frame states/s; "
    "server CPU %.3fc, bench CPU %.3fc\n",
    c.count, c.connected, c.min_fps, c.mean_fps, c.server_cpu, c.client_cpu);
  if (!c.error.empty()) p("   error: %s\n", c.error.c_str());
  const auto& l = r.browser.latency;
  p("   change -> first frame state with its version: %d changes (lost %d), p50 %.2f ms, p95 "
    "%.2f ms, p99 %.2f ms\n",
    l.changes, l.lost, l.p50, l.p95, l.p99);
  if (!l.error.empty()) p("   error: %s\n", l.error.c_str());
}

void print_class(const BenchResult& r, Lines& p) {
  const auto& c = r.class_render;
  p("\n8. A class switched to the browser: %d rooms, one viewer each, 640x480 / 30 fps\n",
    r.ran("class") ? c.rooms : 0);
  if (skipped(r, p, "class")) return;
  p("%-16s %9s %8s %9s %11s %9s %11s\n", "drawn by", "connected", "min /s", "mean /s", "server CPU",
    "RSS MiB", "bench CPU");
  using Row = std::pair<const char*, const CrowdPoint*>;
  for (const auto& [who, point] :
       {Row{"server (JPEG)", &c.server}, Row{"browser (state)", &c.browser}})
    p("%-16s %9d %8.1f %9.1f %10.3fc %9.1f %10.3fc\n", who, point->connected, point->min_fps,
      point->mean_fps, point->server_cpu, point->rss_kib / 1024.0, point->client_cpu);
  p("   POST /api/class/render {\"render\":\"browser\"} -> every viewer in browser mode: %.0f "
    "ms\n",
    c.switch_ms);
  if (!c.error.empty()) p("   error: %s\n", c.error.c_str());
}

void print_links(const BenchResult& r, Lines& p) {
  const auto& l = r.links;
  p("\n9. Quality per link: one room at 640x480 / 30 fps, viewers behind the pacing relay beside "
    "an unshaped one (%.0f s)\n",
    r.ran("links") ? l.seconds : 0.0);
  if (skipped(r, p, "links")) return;
  p("%-20s %8s %10s %9s %8s %6s %10s %10s\n", "link", "fps", "settled s", "tier", "changes", "ups",
    "full share", "kB/frame");
  for (const auto& v : l.viewers)
    p("%-20s %8.1f %10.2f %9s %8d %6d %9.0f%% %10.1f\n", v.link.c_str(), v.fps, v.settle_s,
      v.tier.c_str(), v.changes, v.ups, v.full_share * 100, v.bytes_per_frame / 1000);
  p("   tiers encoded in the window: full %.0f, lighter %.0f, small %.0f; added encode time "
    "%.0f%% of the full tier's; with every viewer on full: %.0f other JPEGs\n",
    l.full_frames, l.lighter_frames, l.small_frames, l.added_encode * 100, l.extra_when_all_full);
  p("   small tier made from one frame: box downscale + encode %.2f ms (%.1f kB), DCT-scaled "
    "decode + encode %.2f ms (%.1f kB); full encode %.2f ms\n",
    l.small.box_ms, l.small.box_bytes / 1000, l.small.dct_ms, l.small.dct_bytes / 1000,
    l.small.full_ms);
  p("   drag at 2 Mbit/s (10 changes/s, paused): %d changes (lost %d), change -> frame p50 %.0f "
    "ms, p95 %.0f ms, at tier %s; the still %.0f ms after the last change, tier %s\n",
    l.drag_changes, l.drag_lost, l.drag_p50, l.drag_p95, l.drag_tier.c_str(), l.still_ms,
    l.still_tier.empty() ? "none" : l.still_tier.c_str());
  if (!l.error.empty()) p("   error: %s\n", l.error.c_str());
}

void print_scale(const BenchResult& r, Lines& p) {
  p("\n10. The cost of one more viewer: epoll viewers, a fresh server per point, 640x480 / 30 "
    "fps%s\n",
    r.quick ? " (--quick: counts scaled down)" : "");
  if (skipped(r, p, "scale")) return;
  p("%-8s %7s %6s %9s %9s %8s %8s %10s %9s %8s %9s %9s %11s\n", "mode", "viewers", "rooms",
    "upgraded", "upgrade s", "min /s", "median/s", "server CPU", "us/msg", "RSS MiB", "KiB/view",
    "bench CPU", "healthz max");
  for (const auto& s : r.scale.points) {
    p("%-8s %7d %6d %9d %9.2f %8.1f %8.1f %9.3fc %9.1f %8.1f %9.1f %8.3fc %8.1f ms\n",
      s.mode.c_str(), s.viewers, s.rooms, s.upgraded, s.upgrade_s, s.min_rate, s.median_rate,
      s.server_cpu, s.us_per_message, s.rss_kib / 1024.0, s.rss_per_viewer_kib, s.client_cpu,
      s.healthz_max_ms);
    if (!s.error.empty()) p("   error: %s\n", s.error.c_str());
  }
}

void print_shader(const BenchResult& r, Lines& p) {
  const auto& s = r.shader;
  p("\n11. A room's own shader: PUT at 640x480, then %d rooms applying one every 2 s beside a "
    "watched room\n",
    r.ran("shader") ? s.load_rooms : 0);
  if (skipped(r, p, "shader")) return;
  p("   PUT -> answer: p50 %.0f ms, p90 %.0f ms, max %.0f ms; PUT -> first frame with it: p50 "
    "%.0f ms, p90 %.0f ms, max %.0f ms (%d runs)\n",
    s.answer_p50, s.answer_p90, s.answer_max, s.frame_p50, s.frame_p90, s.frame_max, s.applies);
  p("   the watched room: %.1f fps before, %.1f fps over %.0f s while %d rooms applied (theirs: "
    "lowest %.1f, mean %.1f fps); server CPU %.2f cores\n",
    s.watched_before.mean_fps, s.watched_during.mean_fps, s.load_seconds, s.load_rooms,
    s.applying.min_fps, s.applying.mean_fps, s.watched_during.server_cpu);
  p("   PUTs: %d applied, %d busy (503), %d other; PUT -> answer p50 %.0f ms, max %.0f ms\n",
    s.puts_applied, s.puts_busy, s.puts_other, s.put_p50, s.put_max);
  if (!s.error.empty()) p("   error: %s\n", s.error.c_str());
}

void print_memory(const BenchResult& r, Lines& p) {
  p("\nMemory: peak RSS (VmHWM) of each section's server process\n");
  for (const auto& m : r.memory)
    p("   %-8s %7.1f MiB  (%s)\n", m.section.c_str(), m.hwm_kib / 1024.0, m.what.c_str());
  if (!r.ran("e2e") && !r.ran("latency") && !r.ran("fanout") && !r.ran("rooms") &&
      !r.ran("browser") && !r.ran("class") && !r.ran("links") && !r.ran("scale") &&
      !r.ran("shader"))
    p("   not run (--sections: no server section)\n");
  p("   Frames are per room (a few RGBA buffers + the latest JPEG per room and size), shared by\n"
    "   every viewer (one pending frame each): memory follows rooms x sizes, not viewers or "
    "time.\n");
}

void print_targets(const BenchResult& r, Lines& p) {
  p("\nTargets (-- : its section was not run)\n");
  for (const auto& t : targets(r)) {
    const char* mark = t.outcome == Outcome::Met      ? "met "
                       : t.outcome == Outcome::Missed ? "MISS"
                                                      : " -- ";
    p("   [%s] %-50s %s\n", mark, t.name.c_str(), t.measured.c_str());
  }
}

}  // namespace

void print_table(const BenchResult& r, std::ostream& out) {
  Lines p(out);
  print_header(r, p);
  print_bare(r, p);
  print_e2e(r, p);
  print_latency(r, p);
  print_fanout(r, p);
  print_rooms(r, p);
  print_browser(r, p);
  print_class(r, p);
  print_links(r, p);
  print_scale(r, p);
  print_shader(r, p);
  print_memory(r, p);
  print_targets(r, p);
}

}  // namespace litstream::bench
