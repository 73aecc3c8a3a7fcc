// litstream bench: the bare render/readback/encode loop, then the real server on loopback with
// WebSocket viewers (end to end, latency, fan-out, rooms, idle, browser rendering, links, a class
// switched to the browser); a table, and JSON (--json).
#include <algorithm>
#include <boost/program_options.hpp>
#include <chrono>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <optional>
#include <sstream>
#include <thread>

#include "bench/bare_loop.hpp"
#include "bench/report.hpp"
#include "bench/scenarios.hpp"
#include "bench/stats.hpp"
#include "cli/commands.hpp"
#include "cli/option_list.hpp"
#include "cli/read_options.hpp"

namespace litstream::cli {

namespace po = boost::program_options;

namespace {

bool parse_sizes(const std::vector<std::string>& args, std::vector<bench::Size>& out) {
  out.clear();
  for (const auto& item : split_list(args)) {
    bench::Size s;
    char x = 0;
    std::stringstream is(item);
    if (!(is >> s.width >> x >> s.height) || x != 'x' || s.width < 64 || s.width > 1920 ||
        s.height < 64 || s.height > 1080 || !is.eof())
      return false;
    out.push_back(s);
  }
  return !out.empty();
}

std::string machine_name() {
  std::ifstream in("/proc/cpuinfo");
  std::string line, model;
  while (std::getline(in, line))
    if (line.rfind("model name", 0) == 0) {
      model = line.substr(line.find(':') + 2);
      break;
    }
  return std::to_string(std::thread::hardware_concurrency()) + " CPUs" +
         (model.empty() ? "" : " (" + model + ")");
}

// The command line into `o`; an exit status when the command ends here (--help, bad input).
std::optional<int> read_bench_options(int argc, char** argv, bench::BenchOptions& o) {
  std::vector<std::string> sizes, sections;
  double seconds = 0;
  po::options_description desc(
      "litstream bench: measure render, readback and encode, then the real server on loopback\n"
      "(end to end, change-to-frame latency, fan-out, rooms, idle, browser rendering, a class "
      "switched\nto the browser, quality per link through a pacing relay, thousands of viewers, a "
      "room's own shader). "
      "Prints a "
      "table.\nOptions");
  desc.add_options()("help,h", "show this help")("json", po::value(&o.json_path),
                                                 "also write the results as JSON to FILE")(
      "quick", po::bool_switch(&o.quick), "short windows (a smoke run, under a minute)")(
      "seconds", po::value(&seconds),
      "measuring window of each server point (default 4, --quick 1)")(
      "sections", po::value(&sections)->multitoken(),
      "run only these: bare,e2e,latency,fanout,rooms,browser,class,links,scale,shader (rooms "
      "includes idle; e2e ratios need bare)")(
      "sizes", po::value(&sizes)->multitoken(),
      "sizes of the bare loop and end-to-end runs, e.g. 640x480,1280x720 (default 640x480 1280x720 "
      "1920x1080)");
  po::variables_map vm;
  if (const auto parsed = read_options("bench", desc, vm, [&] {
        po::store(po::parse_command_line(argc, argv, desc), vm);
      }))
    return *parsed;
  if (!sizes.empty() && !parse_sizes(sizes, o.sizes)) {
    std::cerr << "litstream bench: --sizes takes WxH items (64..1920 x 64..1080), e.g. "
                 "640x480,1280x720\n";
    return 2;
  }
  if (o.quick) {
    o.seconds = 1.0;
    o.bare_seconds = 0.5;
    o.latency_changes = 100;
    o.idle_seconds = 2.0;
    o.scale_browser = {{100, 4}, {200, 8}};  // the full run's 1000..5000 take a minute
    o.scale_jpeg = {1, 20};
    o.shader_applies = 5;
    o.shader_load_seconds = 4.0;
  }
  if (vm.count("seconds")) {
    if (!(seconds >= 0.2 && seconds <= 60)) {
      std::cerr << "litstream bench: --seconds must be 0.2..60\n";
      return 2;
    }
    o.seconds = seconds;
  }
  if (!sections.empty()) {
    o.sections = split_list(sections);
    for (const auto& s : o.sections)
      if (std::ranges::find(bench::kSections, s) == std::ranges::end(bench::kSections)) {
        std::cerr << "litstream bench: unknown section '" << s
                  << "' (bare, e2e, latency, fanout, rooms, browser, class, links, scale, "
                     "shader)\n";
        return 2;
      }
  }
  o.data_dir = default_data_dir().string();
  return std::nullopt;
}

// Runs every section asked for into `r`; false when one threw (its error is printed).
bool run_sections(const bench::BenchOptions& o, bench::BenchResult& r) {
  bool ok = true;
  auto section = [&](const char* name, auto&& body) {
    std::cerr << "litstream bench: " << name << "...\n";
    try {
      body();
    } catch (const std::exception& e) {
      ok = false;
      std::cerr << "litstream bench: " << name << " failed: " << e.what() << "\n";
    }
  };
  if (r.ran("bare")) section("bare loop", [&] { r.bare = bench::run_bare_loop(o, r.gl_renderer); });
  if (r.ran("e2e")) section("end to end", [&] { r.e2e = bench::run_e2e(o, r.bare, r.memory); });
  if (r.ran("latency")) section("latency", [&] { r.latency = bench::run_latency(o, r.memory); });
  if (r.ran("fanout")) section("fan-out", [&] { r.fanout = bench::run_fanout(o, r.memory); });
  if (r.ran("rooms"))
    section("rooms and idle", [&] {
      r.sphere_reference = bench::run_sphere_reference(o);
      r.rooms = bench::run_rooms_and_idle(o, r.idle, r.memory);
    });
  if (r.ran("browser"))
    section("browser rendering", [&] { r.browser = bench::run_browser(o, r.memory); });
  if (r.ran("class"))
    section("a class switched to the browser",
            [&] { r.class_render = bench::run_class_render(o, r.memory); });
  if (r.ran("links")) section("quality per link", [&] { r.links = bench::run_links(o, r.memory); });
  if (r.ran("scale"))
    section("the cost of one more viewer", [&] { r.scale = bench::run_scale(o); });
  if (r.ran("shader"))
    section("a room's own shader", [&] { r.shader = bench::run_shader(o, r.memory); });
  return ok;
}

// Every section asked for produced its figures, none with an error.
bool has_every_figure(const bench::BenchOptions& o, const bench::BenchResult& r) {
  bool ok = true;
  if (r.ran("bare")) ok = ok && r.bare.size() == o.sizes.size();
  if (r.ran("e2e")) ok = ok && r.e2e.size() == o.sizes.size();
  if (r.ran("latency")) ok = ok && r.latency.error.empty() && r.latency.changes > 0;
  if (r.ran("fanout")) ok = ok && r.fanout.size() == o.fanout.size();
  if (r.ran("rooms"))
    ok = ok && r.rooms.size() == o.rooms.size() && r.idle.error.empty() && r.idle.seconds > 0 &&
         r.sphere_reference.frames > 0;
  for (const auto& e : r.e2e) ok = ok && e.error.empty();
  for (const auto& p : r.fanout) ok = ok && p.error.empty();
  for (const auto& p : r.rooms) ok = ok && p.error.empty();
  if (r.ran("browser")) {
    ok = ok && r.browser.viewers.size() == 3 && r.browser.crowd.error.empty() &&
         r.browser.latency.error.empty() && r.browser.latency.changes > 0;
    for (const auto& v : r.browser.viewers) ok = ok && v.error.empty();
  }
  if (r.ran("class"))
    ok = ok && r.class_render.error.empty() && r.class_render.browser.connected == o.class_rooms;
  if (r.ran("links")) ok = ok && r.links.error.empty() && r.links.viewers.size() == 3;
  if (r.ran("scale")) {
    ok = ok && r.scale.points.size() == o.scale_browser.size() + o.scale_jpeg.size();
    for (const auto& p : r.scale.points) ok = ok && p.error.empty();
  }
  if (r.ran("shader")) ok = ok && r.shader.error.empty() && r.shader.applies > 0;
  return ok;
}

}  // namespace

int run_bench(int argc, char** argv) {
  bench::BenchOptions o;
  if (const auto exit_status = read_bench_options(argc, argv, o)) return *exit_status;

  bench::BenchResult r;
  r.sections = o.sections;
  r.machine = machine_name();
  if (const char* lp = std::getenv("LP_NUM_THREADS")) r.lp_num_threads = lp;
  r.quick = o.quick;
  r.seconds = o.seconds;
  r.load_start = bench::load_average_1m();
  const auto start = std::chrono::steady_clock::now();
  bool ok = run_sections(o, r);
  r.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  r.load_end = bench::load_average_1m();
  ok = has_every_figure(o, r) && ok;

  bench::print_table(r, std::cout);
  if (!o.json_path.empty()) {
    std::ofstream out(o.json_path);
    out << bench::to_json(r).dump(2) << "\n";
    if (!out) {
      std::cerr << "litstream bench: cannot write " << o.json_path << "\n";
      return 1;
    }
  }
  if (!ok) std::cerr << "litstream bench: some sections failed (see the errors above)\n";
  return ok ? 0 : 1;
}

}  // namespace litstream::cli
