// Server sections of the bench (see scenarios.hpp).
#include "bench/scenarios.hpp"

#include <algorithm>
#include <array>
#include <cstdlib>
#include <nlohmann/json.hpp>
#include <random>
#include <stdexcept>
#include <thread>

#include "bench/http_request.hpp"
#include "bench/link_figures.hpp"
#include "bench/pacing_relay.hpp"
#include "bench/scenario_steps.hpp"
#include "bench/server_child.hpp"
#include "bench/stats.hpp"
#include "bench/ws_viewer.hpp"
#include "protocol/client_messages.hpp"
#include "stream/tier.hpp"

namespace litstream::bench {

using namespace std::chrono_literals;

std::vector<E2eResult> run_e2e(const BenchOptions& o, const std::vector<BareResult>& bare,
                               std::vector<SectionMemory>& memory) {
  std::vector<E2eResult> out;
  ServerChild server(o.server_exe, server_args(o));
  const int fps = server_max_fps(server, 60);
  for (std::size_t i = 0; i < o.sizes.size(); ++i) {
    const Size size = o.sizes[i];
    E2eResult r;
    r.size = size;
    r.fps_requested = fps;
    for (const auto& b : bare)
      if (b.size.width == size.width && b.size.height == size.height) r.bare_fps = b.fps;
    try {
      ViewerPool pool;
      auto v = pool.add(server.port(), room_ws("e2e-" + size.label()));
      join(*v);
      configure(*v, stream_patch(size.width, size.height, fps, o.quality));
      sleep_s(warmup_seconds(o));
      const auto t0 = Clock::now();
      const double c0 = server.cpu_seconds();
      sleep_s(o.seconds);
      const auto t1 = Clock::now();
      const double c1 = server.cpu_seconds();
      const double dt = seconds_between(t0, t1);
      r.fps = double(v->frames_between(t0, t1)) / dt;
      r.jpeg_bytes = v->mean_bytes_between(t0, t1);
      r.server_cpu = (c1 - c0) / dt;
      r.ratio = r.bare_fps > 0 ? r.fps / r.bare_fps : 0;
      if (v->failed()) r.error = "viewer failed: " + v->error();
    } catch (const std::exception& e) {
      r.error = with_stderr(e.what(), server);
    }
    out.push_back(r);
    sleep_s(0.2);  // the room's viewer has gone: it stops rendering
  }
  memory.push_back({"e2e", server.hwm_kib(),
                    std::to_string(o.sizes.size()) + " rooms, one size each, 1 viewer"});
  return out;
}

namespace {

// Changes come at random phases of the frame clock, one at a time, spaced by 0..2 frame periods
// after the previous one was seen: below the frame rate, as a user's edits are. Each is timed
// from sending it to the first frame (JPEG or frame state) with its version at `v`.
void measure_latency(const BenchOptions& o, Viewer& v, LatencyResult& r) {
  std::mt19937 rng(6);
  std::uniform_real_distribution<double> gap(0.0, 2.0 / r.fps);
  std::vector<double> ms;
  const auto give_up = Clock::now() + 90s;
  for (int i = 0; i < o.latency_changes && Clock::now() < give_up; ++i) {
    sleep_s(gap(rng));
    const double a = 0.1 + 0.004 * (i % 50);
    const std::string text =
        protocol::wire_text(protocol::ParamsRequest{json{{"light", {{"ambient", {a, a, a}}}}}});
    const std::uint64_t before = v.params_version();
    const auto t0 = Clock::now();
    v.send_text(text);
    const auto version = v.wait_params_after(before, t0 + 2s);
    const auto arrived = version ? v.wait_frame_version(*version, t0 + 2s) : std::nullopt;
    if (!arrived) {
      ++r.lost;
      if (v.finished()) throw std::runtime_error("viewer closed: " + v.error());
      continue;
    }
    ms.push_back(std::chrono::duration<double, std::milli>(*arrived - t0).count());
  }
  r.changes = int(ms.size());
  r.p50 = percentile(ms, 50);
  r.p95 = percentile(ms, 95);
  r.p99 = percentile(ms, 99);
  r.min = percentile(ms, 0);
  r.max = percentile(ms, 100);
  r.mean = mean(ms);
}

}  // namespace

LatencyResult run_latency(const BenchOptions& o, std::vector<SectionMemory>& memory) {
  LatencyResult r;
  r.size = {640, 480};
  r.fps = 30;
  ServerChild server(o.server_exe, server_args(o));
  try {
    ViewerPool pool;
    auto v = pool.add(server.port(), room_ws("latency"));
    join(*v);
    configure(*v, stream_patch(r.size.width, r.size.height, r.fps, o.quality));
    sleep_s(o.quick ? 0.5 : 1.0);
    measure_latency(o, *v, r);
  } catch (const std::exception& e) {
    r.error = with_stderr(e.what(), server);
  }
  memory.push_back({"latency", server.hwm_kib(), "1 room at 640x480, 1 viewer"});
  return r;
}

std::vector<CrowdPoint> run_fanout(const BenchOptions& o, std::vector<SectionMemory>& memory) {
  std::vector<CrowdPoint> out;
  ServerChild server(o.server_exe, server_args(o));
  ViewerPool pool;
  std::vector<std::shared_ptr<Viewer>> viewers;
  std::uint64_t version = 0;
  for (const int n : o.fanout) {
    CrowdPoint p;
    p.count = n;
    try {
      const std::size_t had = viewers.size();
      while (int(viewers.size()) < n) viewers.push_back(pool.add(server.port(), room_ws("fanout")));
      for (std::size_t i = had; i < viewers.size(); ++i) join(*viewers[i]);
      if (version == 0) version = configure(*viewers[0], stream_patch(640, 480, 30, o.quality));
      const auto deadline = Clock::now() + 10s;
      for (const auto& v : viewers)
        if (!v->wait_frame_version(version, deadline))
          throw std::runtime_error("a viewer got no frame: " + v->error());
      measure_window(o, server, viewers, p);
    } catch (const std::exception& e) {
      p.error = with_stderr(e.what(), server);
    }
    out.push_back(p);
    if (!p.error.empty()) break;
  }
  pool.close_all(3000ms);
  memory.push_back({"fanout", server.hwm_kib(),
                    "1 room at 640x480, up to " +
                        std::to_string(o.fanout.empty() ? 0 : o.fanout.back()) + " viewers"});
  return out;
}

std::vector<CrowdPoint> run_rooms_and_idle(const BenchOptions& o, IdleResult& idle,
                                           std::vector<SectionMemory>& memory) {
  std::vector<CrowdPoint> out;
  ServerChild server(o.server_exe, server_args(o));
  {
    ViewerPool pool;
    std::vector<std::shared_ptr<Viewer>> viewers;
    for (const int n : o.rooms) {
      CrowdPoint p;
      p.count = n;
      try {
        while (int(viewers.size()) < n) {
          auto v = pool.add(server.port(), room_ws("room-" + std::to_string(viewers.size())));
          viewers.push_back(v);
          join(*v);
          configure(*v, stream_patch(640, 480, 30, o.quality));
        }
        measure_window(o, server, viewers, p);
      } catch (const std::exception& e) {
        p.error = with_stderr(e.what(), server);
      }
      out.push_back(p);
      if (!p.error.empty()) break;
    }
    pool.close_all(3000ms);
  }
  memory.push_back(
      {"rooms", server.hwm_kib(),
       std::to_string(o.rooms.empty() ? 0 : o.rooms.back()) + " rooms at 640x480, 1 viewer each"});

  // Idle: the same server once every viewer has left (nothing may keep rendering).
  try {
    sleep_s(1.0);
    const auto t0 = Clock::now();
    const double c0 = server.cpu_seconds();
    sleep_s(o.idle_seconds);
    const double dt = seconds_between(t0, Clock::now());
    idle.seconds = dt;
    idle.cpu_percent = 100.0 * (server.cpu_seconds() - c0) / dt;
    idle.rss_kib = server.rss_kib();
  } catch (const std::exception& e) {
    idle.error = e.what();
  }
  return out;
}

namespace {

// {"type":"view",...} for a viewer of `mode` ("binary" or "json"; "jpeg" sends nothing).
void set_view(Viewer& v, const std::string& mode) {
  if (mode == "jpeg") return;
  protocol::ViewRequest view{protocol::Renderer::Browser, std::nullopt};
  if (mode == "json") view.format = protocol::StateFormat::Json;
  v.send_text(protocol::wire_text(view));
}

}  // namespace

BrowserResult run_browser(const BenchOptions& o, std::vector<SectionMemory>& memory) {
  BrowserResult r;
  ServerChild server(o.server_exe, server_args(o));
  // One viewer at a time, each alone in its room: what one viewer of each kind costs.
  for (const std::string mode : {"jpeg", "binary", "json"}) {
    ViewerCost c;
    c.mode = mode;
    try {
      ViewerPool pool;
      auto v = pool.add(server.port(), room_ws("browser-" + mode));
      join(*v);
      set_view(*v, mode);
      configure(*v, stream_patch(640, 480, 30, o.quality));
      CrowdPoint p;
      const auto [t0, t1] = measure_window(o, server, {v}, p);
      c.fps = p.mean_fps;
      c.message_bytes = v->mean_bytes_between(t0, t1);
      c.bytes_per_second = c.message_bytes * c.fps;
      c.server_cpu = p.server_cpu;
      if (v->failed()) c.error = "viewer failed: " + v->error();
    } catch (const std::exception& e) {
      c.error = with_stderr(e.what(), server);
    }
    r.viewers.push_back(c);
    sleep_s(0.3);  // its room has no viewer now: it stops
  }
  // A crowd of frame-state viewers of one animating room.
  CrowdPoint& p = r.crowd;
  p.count = o.browser_viewers;
  try {
    ViewerPool pool;
    std::vector<std::shared_ptr<Viewer>> viewers;
    while (int(viewers.size()) < o.browser_viewers)
      viewers.push_back(pool.add(server.port(), room_ws("browser-crowd")));
    for (const auto& v : viewers) {
      join(*v);
      set_view(*v, "binary");
    }
    const std::uint64_t version = configure(*viewers[0], stream_patch(640, 480, 30, o.quality));
    const auto deadline = Clock::now() + 20s;
    for (const auto& v : viewers)
      if (!v->wait_frame_version(version, deadline))
        throw std::runtime_error("a browser viewer got no frame state: " + v->error());
    measure_window(o, server, viewers, p);
    pool.close_all(5000ms);
  } catch (const std::exception& e) {
    p.error = with_stderr(e.what(), server);
  }
  // Change -> first frame state with that version, one browser viewer.
  LatencyResult& l = r.latency;
  l.size = {640, 480};
  l.fps = 30;
  try {
    ViewerPool pool;
    auto v = pool.add(server.port(), room_ws("browser-latency"));
    join(*v);
    set_view(*v, "binary");
    configure(*v, stream_patch(640, 480, 30, o.quality));
    sleep_s(o.quick ? 0.5 : 1.0);
    measure_latency(o, *v, l);
  } catch (const std::exception& e) {
    l.error = with_stderr(e.what(), server);
  }
  memory.push_back({"browser", server.hwm_kib(),
                    "3 rooms of 1 viewer, then 1 room of " + std::to_string(o.browser_viewers) +
                        " browser viewers, at 640x480"});
  return r;
}

namespace {

constexpr const char* kTeacherToken = "bench-teacher-token";
constexpr const char* kClass = "bench";

// A teacher's request: throws unless the server answers `want`.
void teacher_request(const ServerChild& server, const HttpCall& call, int want) {
  const HttpReply reply = http_request(server.port(), call);
  if (reply.status != want)
    throw std::runtime_error(call.method + " " + call.target + ": " + std::to_string(reply.status) +
                             " " + reply.body);
}

}  // namespace

ClassRenderResult run_class_render(const BenchOptions& o, std::vector<SectionMemory>& memory) {
  ClassRenderResult r;
  r.rooms = o.class_rooms;
  auto args = server_args(o, o.class_rooms + 1);  // and "default"
  args.insert(args.end(), {"--admin-token", kTeacherToken});
  ServerChild server(o.server_exe, args);
  try {
    ViewerPool pool;
    std::vector<std::shared_ptr<Viewer>> viewers;
    for (int i = 1; i <= o.class_rooms; ++i) {
      const std::string room = std::string(kClass) + "-" + std::to_string(i);
      teacher_request(server, {"POST", "/api/rooms", json{{"name", room}}.dump(), kTeacherToken},
                      201);
      auto v = pool.add(server.port(), room_ws(room));
      v->follow_class_render();
      viewers.push_back(v);
      join(*v);
      configure(*v, stream_patch(640, 480, 30, o.quality));
    }
    r.server.count = r.browser.count = o.class_rooms;
    measure_window(o, server, viewers, r.server);

    const auto asked = Clock::now();
    teacher_request(server,
                    {"POST", std::string("/api/class/render?class=") + kClass,
                     json{{"render", "browser"}}.dump(), kTeacherToken},
                    200);
    const auto deadline = asked + 10s;
    for (const auto& v : viewers)
      if (!v->wait_render("browser", deadline))
        throw std::runtime_error("a viewer did not follow the class to the browser: " + v->error());
    r.switch_ms = std::chrono::duration<double, std::milli>(Clock::now() - asked).count();
    measure_window(o, server, viewers, r.browser);
    pool.close_all(3000ms);
  } catch (const std::exception& e) {
    r.error = with_stderr(e.what(), server);
  }
  memory.push_back({"class", server.hwm_kib(),
                    std::to_string(o.class_rooms) +
                        " rooms at 640x480, 1 viewer each, server- then browser-drawn"});
  return r;
}

}  // namespace litstream::bench

namespace litstream::bench {

namespace {

// The litstream_tier_* counters of /metrics: JPEGs and encode seconds per tier.
struct TierCounters {
  std::array<double, stream::kTierCount> frames{}, seconds{};
};

TierCounters tier_counters(const ServerChild& server) {
  const HttpReply r = http_get(server.port(), "/metrics");
  if (r.status != 200) throw std::runtime_error("GET /metrics: " + std::to_string(r.status));
  TierCounters c;
  const auto read = [&](const std::string& name, std::array<double, stream::kTierCount>& into) {
    for (std::size_t i = 0; i < stream::kTierCount; ++i) {
      const std::string key = name + "{tier=\"" + std::string(stream::kTierNames[i]) + "\"} ";
      const auto at = r.body.find(key);
      if (at == std::string::npos) throw std::runtime_error("/metrics has no " + key);
      into[i] = std::strtod(r.body.c_str() + at + key.size(), nullptr);
    }
  };
  read("litstream_tier_frames_encoded_total", c.frames);
  read("litstream_tier_encode_seconds_total", c.seconds);
  return c;
}

// A drag from `viewer` while paused: `changes` light moves 100 ms apart, each timed to the
// first frame with its version at that viewer; then the still after the last one.
void run_drag(Viewer& viewer, int changes, LinksResult& r) {
  const std::uint64_t first = viewer.params_version() + 1;
  std::vector<Clock::time_point> sent;
  for (int i = 0; i < changes; ++i) {
    sent.push_back(Clock::now());
    const double x = -2.0 + 4.0 * i / std::max(1, changes - 1);
    viewer.send_text(protocol::wire_text(
        protocol::ParamsRequest{json{{"light", {{"position", {x, 2.0, 2.0}}}}}}));
    sleep_s(0.1);
  }
  sleep_s(1.0);  // the still comes 150 ms after the last change; the slow link takes its time
  const auto frames = viewer.arrivals();
  std::vector<double> ms;
  std::array<int, stream::kTierCount> drag_tiers{};
  for (int i = 0; i < changes; ++i) {
    const std::uint64_t version = first + static_cast<std::uint64_t>(i);
    const auto it = std::find_if(frames.begin(), frames.end(), [&](const Viewer::Arrival& f) {
      return f.version >= version && f.at >= sent[i];
    });
    if (it == frames.end()) {
      ++r.drag_lost;
      continue;
    }
    ms.push_back(std::chrono::duration<double, std::milli>(it->at - sent[i]).count());
    if (i > 0 && i + 1 < changes) ++drag_tiers[static_cast<std::size_t>(it->tier)];
  }
  r.drag_changes = changes;
  r.drag_p50 = percentile(ms, 50);
  r.drag_p95 = percentile(ms, 95);
  const auto most = std::max_element(drag_tiers.begin(), drag_tiers.end()) - drag_tiers.begin();
  r.drag_tier = std::string(stream::kTierNames[static_cast<std::size_t>(most)]);
  // The still: the last frame of the last version, a frame after the first one of it.
  const std::uint64_t last = first + static_cast<std::uint64_t>(changes - 1);
  const auto first_of_last =
      std::find_if(frames.begin(), frames.end(),
                   [&](const Viewer::Arrival& f) { return f.version >= last; });
  const auto still = std::find_if(frames.rbegin(), frames.rend(),
                                  [&](const Viewer::Arrival& f) { return f.version == last; });
  if (first_of_last != frames.end() && still != frames.rend() && &*still != &*first_of_last) {
    r.still_ms = std::chrono::duration<double, std::milli>(still->at - sent.back()).count();
    r.still_tier = std::string(stream::tier_name(still->tier));
  }
}

}  // namespace

LinksResult run_links(const BenchOptions& o, std::vector<SectionMemory>& memory) {
  LinksResult r;
  r.seconds = o.quick ? 5.0 : 10.0;
  ServerChild server(o.server_exe, server_args(o));
  try {
    // Relays first: they outlive the viewers (the pool closes them first).
    PacingRelay slow(server.port(), LinkShape{2e6, 40ms});
    PacingRelay medium(server.port(), LinkShape{10e6, 20ms});
    ViewerPool pool;
    const std::string room = room_ws("links");
    auto unshaped = pool.add(server.port(), room);
    join(*unshaped);
    configure(*unshaped, stream_patch(640, 480, 30, o.quality));
    // Every viewer on the full tier: no other tier is encoded.
    const TierCounters alone = tier_counters(server);
    sleep_s(o.quick ? 1.0 : 2.0);
    const TierCounters alone_after = tier_counters(server);
    r.extra_when_all_full =
        alone_after.frames[1] - alone.frames[1] + alone_after.frames[2] - alone.frames[2];

    auto v2 = pool.add(slow.port(), room);
    auto v10 = pool.add(medium.port(), room);
    join(*v2);
    join(*v10);
    const auto joined = Clock::now();
    const TierCounters before = tier_counters(server);
    sleep_s(r.seconds);
    const auto end = Clock::now();
    const TierCounters after = tier_counters(server);
    r.viewers = {summarize_link("unshaped", unshaped->arrivals(), joined, end),
                 summarize_link("2 Mbit/s + 40 ms", v2->arrivals(), joined, end),
                 summarize_link("10 Mbit/s + 20 ms", v10->arrivals(), joined, end)};
    const auto delta = [&](const std::array<double, stream::kTierCount>& a,
                           const std::array<double, stream::kTierCount>& b,
                           std::size_t i) { return b[i] - a[i]; };
    r.full_frames = delta(before.frames, after.frames, 0);
    r.lighter_frames = delta(before.frames, after.frames, 1);
    r.small_frames = delta(before.frames, after.frames, 2);
    const double full_s = delta(before.seconds, after.seconds, 0);
    r.added_encode =
        full_s > 0
            ? (delta(before.seconds, after.seconds, 1) + delta(before.seconds, after.seconds, 2)) /
                  full_s
            : 0;

    configure(*unshaped, json{{"animation", {{"playing", false}}}});
    sleep_s(0.5);
    run_drag(*v2, o.quick ? 15 : 30, r);
    // The small tier made both ways, in this process while the room is still (no render).
    const HttpReply frame = http_get(server.port(), "/api/rooms/links/frame.jpg");
    if (frame.status != 200)
      throw std::runtime_error("GET frame.jpg: " + std::to_string(frame.status));
    r.small = measure_small_tier(frame.body, o.quality, o.quick ? 50 : 300);
    pool.close_all(3000ms);
  } catch (const std::exception& e) {
    r.error = with_stderr(e.what(), server);
  }
  memory.push_back({"links", server.hwm_kib(),
                    "1 room at 640x480, 3 viewers: 2 behind the pacing relay, 1 unshaped"});
  return r;
}

}  // namespace litstream::bench
