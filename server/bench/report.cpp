// The bench's figures and targets as JSON (see report.hpp).
#include "bench/report.hpp"

#include <string>

#include "bench/targets.hpp"

namespace litstream::bench {

namespace {

using json = nlohmann::json;

json stage(const StageStats& s) {
  return {{"median_ms", s.median_ms}, {"p99_ms", s.p99_ms}, {"mean_ms", s.mean_ms}};
}

json bare_point(const BareResult& b) {
  return {{"size", b.size.label()},
          {"width", b.size.width},
          {"height", b.size.height},
          {"frames", b.frames},
          {"draw_readback_split", b.split},
          {b.split ? "draw" : "draw_readback", stage(b.draw)},
          {"readback", b.split ? stage(b.readback) : json(nullptr)},
          {"encode", stage(b.encode)},
          {"total", stage(b.total)},
          {"jpeg_bytes", b.jpeg_bytes},
          {"fps", b.fps},
          {"cpu_ms_per_frame", b.cpu_ms}};
}

json crowd(const std::vector<CrowdPoint>& v, const char* count_name) {
  json a = json::array();
  for (const auto& p : v)
    a.push_back({{count_name, p.count},
                 {"connected", p.connected},
                 {"min_fps", p.min_fps},
                 {"mean_fps", p.mean_fps},
                 {"server_cpu_cores", p.server_cpu},
                 {"bench_client_cpu_cores", p.client_cpu},
                 {"server_rss_kib", p.rss_kib},
                 {"error", p.error}});
  return a;
}

}  // namespace

json to_json(const BenchResult& r) {
  json j;
  j["machine"] = {{"cpu", r.machine},
                  {"gl_renderer", r.gl_renderer},
                  {"lp_num_threads", r.lp_num_threads},
                  {"load_1m_start", r.load_start},
                  {"load_1m_end", r.load_end},
                  {"wall_seconds", r.wall_seconds},
                  {"quick", r.quick},
                  {"window_seconds", r.seconds}};
  // Which sections ran; a section not run has no member of its own ("idle" is part of "rooms").
  j["sections"] = json::object();
  for (const auto s : kSections) j["sections"][std::string(s)] = r.ran(s);
  if (r.ran("bare")) {
    j["bare"] = json::array();
    for (const auto& b : r.bare) j["bare"].push_back(bare_point(b));
  }
  if (r.ran("e2e")) {
    j["e2e"] = json::array();
    for (const auto& e : r.e2e)
      j["e2e"].push_back({{"size", e.size.label()},
                          {"stream_fps", e.fps_requested},
                          {"fps", e.fps},
                          {"bare_fps", e.bare_fps},
                          {"ratio", e.ratio},
                          {"jpeg_bytes", e.jpeg_bytes},
                          {"server_cpu_cores", e.server_cpu},
                          {"error", e.error}});
  }
  if (r.ran("latency")) {
    const auto& l = r.latency;
    j["latency"] = {{"size", l.size.label()}, {"fps", l.fps},    {"changes", l.changes},
                    {"lost", l.lost},         {"p50_ms", l.p50}, {"p95_ms", l.p95},
                    {"p99_ms", l.p99},        {"min_ms", l.min}, {"max_ms", l.max},
                    {"mean_ms", l.mean},      {"error", l.error}};
  }
  if (r.ran("fanout")) j["fanout"] = crowd(r.fanout, "viewers");
  if (r.ran("rooms")) {
    j["rooms"] = crowd(r.rooms, "rooms");
    j["rooms_sphere_reference"] = bare_point(r.sphere_reference);
    j["idle"] = {{"seconds", r.idle.seconds},
                 {"cpu_percent_of_core", r.idle.cpu_percent},
                 {"server_rss_kib", r.idle.rss_kib},
                 {"error", r.idle.error}};
  }
  if (r.ran("browser")) {
    json viewers = json::array();
    for (const auto& v : r.browser.viewers)
      viewers.push_back({{"mode", v.mode},
                         {"fps", v.fps},
                         {"bytes_per_second", v.bytes_per_second},
                         {"message_bytes", v.message_bytes},
                         {"server_cpu_cores", v.server_cpu},
                         {"error", v.error}});
    const auto& l = r.browser.latency;
    j["browser"] = {{"viewers", viewers},
                    {"crowd", crowd({r.browser.crowd}, "viewers")[0]},
                    {"latency",
                     {{"changes", l.changes},
                      {"lost", l.lost},
                      {"p50_ms", l.p50},
                      {"p95_ms", l.p95},
                      {"p99_ms", l.p99},
                      {"max_ms", l.max},
                      {"error", l.error}}}};
  }
  if (r.ran("class")) {
    const auto& c = r.class_render;
    j["class"] = {{"rooms", c.rooms},
                  {"server_drawn", crowd({c.server}, "rooms")[0]},
                  {"browser_drawn", crowd({c.browser}, "rooms")[0]},
                  {"switch_ms", c.switch_ms},
                  {"error", c.error}};
  }
  if (r.ran("links")) {
    const auto& l = r.links;
    json viewers = json::array();
    for (const auto& v : l.viewers)
      viewers.push_back({{"link", v.link},
                         {"fps", v.fps},
                         {"settle_s", v.settle_s},
                         {"tier", v.tier},
                         {"changes", v.changes},
                         {"ups", v.ups},
                         {"full_share", v.full_share},
                         {"bytes_per_frame", v.bytes_per_frame}});
    j["links"] = {
        {"seconds", l.seconds},
        {"viewers", viewers},
        {"encoded",
         {{"full", l.full_frames}, {"lighter", l.lighter_frames}, {"small", l.small_frames}}},
        {"added_encode", l.added_encode},
        {"extra_when_all_full", l.extra_when_all_full},
        {"small_tier",
         {{"full_ms", l.small.full_ms},
          {"box_ms", l.small.box_ms},
          {"dct_ms", l.small.dct_ms},
          {"box_bytes", l.small.box_bytes},
          {"dct_bytes", l.small.dct_bytes}}},
        {"drag",
         {{"changes", l.drag_changes},
          {"lost", l.drag_lost},
          {"p50_ms", l.drag_p50},
          {"p95_ms", l.drag_p95},
          {"tier", l.drag_tier},
          {"still_ms", l.still_ms},
          {"still_tier", l.still_tier}}},
        {"error", l.error}};
  }
  if (r.ran("scale")) {
    j["scale"] = json::array();
    for (const auto& p : r.scale.points)
      j["scale"].push_back({{"mode", p.mode},
                            {"viewers", p.viewers},
                            {"rooms", p.rooms},
                            {"upgraded", p.upgraded},
                            {"upgrade_s", p.upgrade_s},
                            {"min_rate", p.min_rate},
                            {"median_rate", p.median_rate},
                            {"server_cpu_cores", p.server_cpu},
                            {"bench_cpu_cores", p.client_cpu},
                            {"us_per_message", p.us_per_message},
                            {"server_rss_kib", p.rss_kib},
                            {"server_rss_start_kib", p.rss_start_kib},
                            {"rss_per_viewer_kib", p.rss_per_viewer_kib},
                            {"healthz_p50_ms", p.healthz_p50_ms},
                            {"healthz_max_ms", p.healthz_max_ms},
                            {"error", p.error}});
  }
  if (r.ran("shader")) {
    const auto& s = r.shader;
    j["shader"] = {
        {"applies", s.applies},
        {"put_answer_ms", {{"p50", s.answer_p50}, {"p90", s.answer_p90}, {"max", s.answer_max}}},
        {"put_first_frame_ms", {{"p50", s.frame_p50}, {"p90", s.frame_p90}, {"max", s.frame_max}}},
        {"load",
         {{"rooms_applying", s.load_rooms},
          {"seconds", s.load_seconds},
          {"watched_before", crowd({s.watched_before}, "rooms")[0]},
          {"watched_during", crowd({s.watched_during}, "rooms")[0]},
          {"applying", crowd({s.applying}, "rooms")[0]},
          {"puts", {{"applied", s.puts_applied}, {"busy", s.puts_busy}, {"other", s.puts_other}}},
          {"put_ms", {{"p50", s.put_p50}, {"max", s.put_max}}}}},
        {"error", s.error}};
  }
  j["memory"] = json::array();
  for (const auto& m : r.memory)
    j["memory"].push_back({{"section", m.section}, {"peak_rss_kib", m.hwm_kib}, {"held", m.what}});
  // "met": true or false for a target measured; null, with "run": false, for one not run.
  j["targets"] = json::array();
  for (const auto& t : targets(r)) {
    const bool run = t.outcome != Outcome::NotRun;
    j["targets"].push_back({{"target", t.name},
                            {"run", run},
                            {"met", run ? json(t.outcome == Outcome::Met) : json(nullptr)},
                            {"measured", t.measured}});
  }
  return j;
}

}  // namespace litstream::bench
