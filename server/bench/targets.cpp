#include "bench/targets.hpp"

#include <algorithm>
#include <cstdio>
#include <initializer_list>
#include <string>
#include <utility>

namespace litstream::bench {

const CrowdPoint* find_point(const std::vector<CrowdPoint>& v, int count) {
  for (const auto& p : v)
    if (p.count == count && p.error.empty()) return &p;
  return nullptr;
}

namespace {

Target target(std::string name, bool met, std::string measured) {
  return {std::move(name), met ? Outcome::Met : Outcome::Missed, std::move(measured)};
}

Target not_run(std::string name, std::string why = "not run") {
  return {std::move(name), Outcome::NotRun, std::move(why)};
}

std::string fmt(const char* f, double a) {
  char buf[64];
  std::snprintf(buf, sizeof buf, f, a);
  return buf;
}

const ViewerCost* find_viewer(const BrowserResult& b, const std::string& mode) {
  for (const auto& v : b.viewers)
    if (v.mode == mode && v.error.empty() && v.fps > 0) return &v;
  return nullptr;
}

// When `section` was not run: every one of its targets as not run (true).
bool none_run(const BenchResult& r, const char* section, std::initializer_list<std::string> names,
              std::vector<Target>& t) {
  if (r.ran(section)) return false;
  for (const auto& name : names) t.push_back(not_run(name));
  return true;
}

// Browser rendering: a frame-state viewer against a JPEG viewer, a crowd, the latency.
void browser_targets(const BenchResult& r, std::vector<Target>& t) {
  const std::string cpu = "browser viewer: server CPU <= 2% of a JPEG viewer's";
  const std::string bytes = "browser viewer: bytes/s <= 3% of a JPEG viewer's";
  const std::string crowd = "500 browser viewers each >= 29 frame states/s";
  const std::string latency = "change -> frame state p50 <= 5 ms";
  if (none_run(r, "browser", {cpu, bytes, crowd, latency}, t)) return;
  const ViewerCost* jpeg = find_viewer(r.browser, "jpeg");
  const ViewerCost* binary = find_viewer(r.browser, "binary");
  const bool both = jpeg && binary && jpeg->server_cpu > 0 && jpeg->bytes_per_second > 0;
  const double cpu_ratio = both ? binary->server_cpu / jpeg->server_cpu : 0;
  const double bytes_ratio = both ? binary->bytes_per_second / jpeg->bytes_per_second : 0;
  t.push_back(target(cpu, both && cpu_ratio <= 0.02,
                     both ? fmt("%.1f%%", cpu_ratio * 100) : "not measured"));
  t.push_back(target(bytes, both && bytes_ratio <= 0.03,
                     both ? fmt("%.1f%%", bytes_ratio * 100) : "not measured"));
  const CrowdPoint& c = r.browser.crowd;
  const bool crowd_ok = c.error.empty() && c.connected == c.count && c.count >= 500;
  t.push_back(
      target(crowd, crowd_ok && c.min_fps >= 29,
             crowd_ok ? fmt("lowest %.1f/s", c.min_fps) : fmt("%.0f viewers measured", c.count)));
  const auto& l = r.browser.latency;
  t.push_back(
      target(latency, l.error.empty() && l.changes >= 100 && l.p50 <= 5, fmt("%.1f ms", l.p50)));
}

// A crowd of `count` viewers (or rooms) each at >= `fps`.
Target each_at_least(const std::vector<CrowdPoint>& points, int count, double fps,
                     const std::string& name) {
  const CrowdPoint* p = find_point(points, count);
  return target(name, p && p->connected == count && p->min_fps >= fps,
                p ? fmt("lowest %.1f fps", p->min_fps) : "not measured");
}

// One room's viewers.
void fanout_targets(const BenchResult& r, std::vector<Target>& t) {
  const std::string hundred_fps = "100 viewers each >= 29 fps";
  const std::string two_hundred_fps = "200 viewers each >= 29 fps";
  const std::string cpu = "100 viewers: server CPU <= 1.3x one viewer";
  if (none_run(r, "fanout", {hundred_fps, two_hundred_fps, cpu}, t)) return;
  t.push_back(each_at_least(r.fanout, 100, 29, hundred_fps));
  t.push_back(each_at_least(r.fanout, 200, 29, two_hundred_fps));
  const CrowdPoint* one = find_point(r.fanout, 1);
  const CrowdPoint* hundred = find_point(r.fanout, 100);
  const double ratio =
      (one && hundred && one->server_cpu > 0) ? hundred->server_cpu / one->server_cpu : 0;
  t.push_back(target(cpu, one && hundred && ratio <= 1.3,
                     one && hundred ? fmt("%.2fx", ratio) : "not measured"));
}

// Rooms of one viewer each, against a bare loop of one sphere; idle.
void rooms_targets(const BenchResult& r, std::vector<Target>& t) {
  const std::string eight = "8 rooms at 30 fps held (each >= 29 fps)";
  const std::string sixteen = "16 rooms each >= 20 fps";
  const std::string together = "16 rooms serve >= 1.2x a bare loop of one sphere";
  const std::string idle = "idle < 1% of a core";
  if (none_run(r, "rooms", {eight, sixteen, together, idle}, t)) return;
  t.push_back(each_at_least(r.rooms, 8, 29, eight));
  t.push_back(each_at_least(r.rooms, 16, 20, sixteen));
  const CrowdPoint* p = find_point(r.rooms, 16);
  const double bare = r.sphere_reference.fps;
  const double ratio = p && bare > 0 ? p->mean_fps * p->count / bare : 0;
  t.push_back(target(together, p && bare > 0 && ratio >= 1.2,
                     p && bare > 0 ? fmt("%.2fx", ratio) : "not measured"));
  t.push_back(target(idle, r.idle.error.empty() && r.idle.seconds > 0 && r.idle.cpu_percent < 1.0,
                     fmt("%.2f%%", r.idle.cpu_percent)));
}

// A class switched to the browser: what the server still spends, what each viewer gets.
void class_targets(const BenchResult& r, std::vector<Target>& t) {
  const std::string cpu = "30 browser-drawn rooms: server CPU <= 0.3 core";
  const std::string rate = "30 browser-drawn rooms: each >= 29 states/s";
  if (none_run(r, "class", {cpu, rate}, t)) return;
  const auto& c = r.class_render;
  const bool ok = c.error.empty() && c.rooms >= 30 && c.browser.connected == c.rooms;
  t.push_back(target(cpu, ok && c.browser.server_cpu <= 0.3,
                     ok ? fmt("%.2f core", c.browser.server_cpu) : "not measured"));
  t.push_back(target(rate, ok && c.browser.min_fps >= 29,
                     ok ? fmt("lowest %.1f/s", c.browser.min_fps) : "not measured"));
}

// A room's own shader: its apply latency, and the other rooms' rate while 8 rooms apply.
void shader_targets(const BenchResult& r, std::vector<Target>& t) {
  const std::string apply = "shader PUT -> first frame p50 <= 300 ms (640x480)";
  const std::string others = "8 rooms applying every 2 s: a watched room >= 29 fps";
  if (none_run(r, "shader", {apply, others}, t)) return;
  const auto& s = r.shader;
  const bool ok = s.error.empty() && s.applies > 0;
  t.push_back(target(apply, ok && s.frame_p50 <= 300,
                     ok ? fmt("p50 %.0f ms", s.frame_p50) : "not measured"));
  t.push_back(target(others, ok && s.watched_during.mean_fps >= 29,
                     ok ? fmt("%.1f fps", s.watched_during.mean_fps) : "not measured"));
}

const LinkViewer* find_link(const LinksResult& l, const std::string& link) {
  for (const auto& v : l.viewers)
    if (v.link == link) return &v;
  return nullptr;
}

// Quality per link: motion behind slow links, the unshaped viewer untouched, settling, cost,
// and the drag with its still.
void links_targets(const BenchResult& r, std::vector<Target>& t) {
  const std::string slow = "2 Mbit/s viewer >= 20 fps";
  const std::string medium = "10 Mbit/s viewer >= 29 fps";
  const std::string fast = "unshaped viewer: full tier, 30 fps";
  const std::string settle = "shaped viewers settle within 2 s, <= 1 step up in 10 s";
  const std::string cost = "added encode <= 35% of a full encode, 0 when all full";
  const std::string drag = "drag at 2 Mbit/s: change -> frame p50 <= 80 ms";
  const std::string still = "the still after a drag is full quality";
  if (none_run(r, "links", {slow, medium, fast, settle, cost, drag, still}, t)) return;
  const auto& l = r.links;
  const bool ok = l.error.empty();
  const LinkViewer* v2 = ok ? find_link(l, "2 Mbit/s + 40 ms") : nullptr;
  const LinkViewer* v10 = ok ? find_link(l, "10 Mbit/s + 20 ms") : nullptr;
  const LinkViewer* v0 = ok ? find_link(l, "unshaped") : nullptr;
  const auto fps_of = [](const LinkViewer* v) {
    return v ? fmt("%.1f fps", v->fps) : "not measured";
  };
  t.push_back(target(slow, v2 && v2->fps >= 20, fps_of(v2)));
  t.push_back(target(medium, v10 && v10->fps >= 29, fps_of(v10)));
  t.push_back(target(fast, v0 && v0->fps >= 29 && v0->full_share == 1.0,
                     v0 ? fmt("%.1f fps", v0->fps) + ", " + fmt("%.0f%% full", v0->full_share * 100)
                        : "not measured"));
  const bool settled =
      v2 && v10 && v2->settle_s <= 2 && v10->settle_s <= 2 && v2->ups <= 1 && v10->ups <= 1;
  t.push_back(target(settle, settled,
                     v2 && v10 ? fmt("%.2f s", std::max(v2->settle_s, v10->settle_s)) + ", " +
                                     fmt("%.0f ups", double(v2->ups + v10->ups))
                               : "not measured"));
  t.push_back(target(cost, ok && l.added_encode <= 0.35 && l.extra_when_all_full == 0,
                     ok ? fmt("%.0f%%", l.added_encode * 100) +
                              fmt(", %.0f when all full", l.extra_when_all_full)
                        : "not measured"));
  t.push_back(target(drag, ok && l.drag_changes > 0 && l.drag_p50 <= 80,
                     ok ? fmt("p50 %.0f ms", l.drag_p50) : "not measured"));
  t.push_back(target(still, ok && l.still_tier == "full",
                     ok && !l.still_tier.empty() ? l.still_tier + fmt(", %.0f ms", l.still_ms)
                                                 : "none came"));
}

// The point, when it measured anything: one whose crowd did not all upgrade still has figures
// (its targets are missed).
const ScalePoint* find_scale(const ScaleResult& s, const std::string& mode, int viewers) {
  for (const auto& p : s.points)
    if (p.mode == mode && p.viewers == viewers && p.upgraded > 0) return &p;
  return nullptr;
}

// The cost of one more viewer (issue 27's goal): 5000 browser viewers, their set-up, JPEG fan-out.
void scale_targets(const BenchResult& r, std::vector<Target>& t) {
  const std::string rate = "5000 browser viewers in 200 rooms: each >= 29/s";
  const std::string cpu = "5000 browser viewers: server <= 1.2 cores";
  const std::string setup = "5000 viewers connect and upgrade within 10 s";
  const std::string healthz = "/healthz within 100 ms while 5000 connect";
  const std::string rss = "RSS <= 20 KiB per viewer at 5000";
  const std::string fanout = "100 JPEG viewers <= 1.3x the CPU of one";
  const std::string jpeg500 = "500 JPEG viewers of one room each >= 29 fps";
  if (none_run(r, "scale", {rate, cpu, setup, healthz, rss, fanout, jpeg500}, t)) return;
  // A point --quick leaves out is not run; one that failed is missed.
  const auto absent = [&](const std::string& name) {
    return r.quick ? not_run(name, "not run (--quick counts)")
                   : target(name, false, "not measured");
  };
  const auto* b = find_scale(r.scale, "browser", 5000);
  const auto on_5000 = [&](const std::string& name, bool met, const std::string& measured) {
    t.push_back(b ? target(name, met && b->error.empty(), measured) : absent(name));
  };
  on_5000(rate, b && b->min_rate >= 29,
          b ? fmt("lowest %.1f/s", b->min_rate) + fmt(", median %.1f/s", b->median_rate) : "");
  on_5000(cpu, b && b->server_cpu <= 1.2, b ? fmt("%.2f cores", b->server_cpu) : "");
  on_5000(setup, b && b->upgrade_s <= 10,
          b ? fmt("%.2f s", b->upgrade_s) + fmt(", %.0f upgraded", double(b->upgraded)) : "");
  on_5000(healthz, b && b->healthz_max_ms <= 100, b ? fmt("max %.1f ms", b->healthz_max_ms) : "");
  on_5000(rss, b && b->rss_per_viewer_kib <= 20, b ? fmt("%.1f KiB", b->rss_per_viewer_kib) : "");
  const auto* one = find_scale(r.scale, "jpeg", 1);
  const auto* hundred = find_scale(r.scale, "jpeg", 100);
  if (one && hundred && one->error.empty() && hundred->error.empty() && one->server_cpu > 0) {
    const double ratio = hundred->server_cpu / one->server_cpu;
    t.push_back(target(fanout, ratio <= 1.3, fmt("%.2fx", ratio)));
  } else {
    t.push_back(absent(fanout));
  }
  const auto* five = find_scale(r.scale, "jpeg", 500);
  t.push_back(five ? target(jpeg500, five->error.empty() && five->min_rate >= 29,
                            fmt("lowest %.1f fps", five->min_rate))
                   : absent(jpeg500));
}

}  // namespace

std::vector<Target> targets(const BenchResult& r) {
  std::vector<Target> t;
  const std::string e2e_name = "e2e fps >= 90% of bare loop";
  if (!r.ran("e2e")) {
    t.push_back(not_run(e2e_name));
  } else if (!r.ran("bare")) {
    t.push_back(not_run(e2e_name, "no ratio: bare loop not run"));
  } else if (r.e2e.empty()) {
    t.push_back(target(e2e_name, false, "no figures"));
  } else {
    for (const auto& e : r.e2e)
      t.push_back(target(e2e_name + " at " + e.size.label(), e.error.empty() && e.ratio >= 0.9,
                         e.error.empty() ? fmt("%.0f%%", e.ratio * 100) : "error"));
  }
  const std::string full_hd = "1920x1080 end to end >= 80 fps";
  const auto hd = std::find_if(r.e2e.begin(), r.e2e.end(), [](const E2eResult& e) {
    return e.size.width == 1920 && e.size.height == 1080;
  });
  if (hd == r.e2e.end())
    t.push_back(not_run(full_hd, r.ran("e2e") ? "not run (--sizes)" : "not run"));
  else
    t.push_back(target(full_hd, hd->error.empty() && hd->fps >= 80,
                       hd->error.empty() ? fmt("%.1f fps", hd->fps) : "error"));

  const auto& l = r.latency;
  if (r.ran("latency")) {
    const bool lat_ok = l.error.empty() && l.changes >= 100;
    t.push_back(target("latency p50 <= 15 ms", lat_ok && l.p50 <= 15, fmt("%.1f ms", l.p50)));
    t.push_back(target("latency p95 <= 30 ms", lat_ok && l.p95 <= 30, fmt("%.1f ms", l.p95)));
  } else {
    t.push_back(not_run("latency p50 <= 15 ms"));
    t.push_back(not_run("latency p95 <= 30 ms"));
  }

  fanout_targets(r, t);
  rooms_targets(r, t);
  browser_targets(r, t);
  class_targets(r, t);
  links_targets(r, t);
  scale_targets(r, t);
  shader_targets(r, t);
  return t;
}

}  // namespace litstream::bench
