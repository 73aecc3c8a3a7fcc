// What `litstream bench` measures and its options: plain structs, filled by bare_loop.cpp and
// scenarios.cpp, printed and written as JSON by report.cpp.
#pragma once

#include <algorithm>
#include <cstddef>
#include <iterator>
#include <string>
#include <string_view>
#include <vector>

namespace litstream::bench {

// Every section --sections may name, in the order they run (rooms includes idle).
inline constexpr std::string_view kSections[] = {"bare",  "e2e",     "latency", "fanout",
                                                 "rooms", "browser", "class"};

struct Size {
  int width = 0;
  int height = 0;
  std::string label() const { return std::to_string(width) + "x" + std::to_string(height); }
};

struct BenchOptions {
  std::string json_path;      // --json FILE ("" for none)
  bool quick = false;         // --quick: shorter windows, same sections
  double seconds = 4.0;       // measuring window of each e2e / fan-out / rooms point
  double bare_seconds = 2.0;  // timed frames of the bare loop per size (time bound)
  int bare_max_frames = 600;
  int latency_changes = 200;
  double idle_seconds = 3.0;
  int quality = 80;
  int max_fps = 1000;  // the server's --max-fps for the bench
  std::vector<Size> sizes{{640, 480}, {1280, 720}, {1920, 1080}};
  std::vector<int> fanout{1, 10, 50, 100, 200};
  std::vector<int> rooms{1, 4, 8, 16};
  int browser_viewers = 500;  // of one room, in browser mode
  int class_rooms = 30;       // of the class section: one viewer each
  std::string server_exe = "/proc/self/exe";
  std::string data_dir;  // holds shaders/ and textures/ for the bare loop
  std::vector<std::string> sections{std::begin(kSections), std::end(kSections)};  // --sections
};

struct StageStats {
  double median_ms = 0, p99_ms = 0, mean_ms = 0;
};

struct BareResult {
  Size size;
  int frames = 0;
  bool split = false;  // draw and readback timed apart (else draw = draw + readback)
  StageStats draw, readback, encode, total;
  double jpeg_bytes = 0;  // mean
  double fps = 0;     // frames / wall time of the timed loop (render + readback + encode, serial)
  double cpu_ms = 0;  // process CPU (all threads) per frame
};

struct E2eResult {
  Size size;
  int fps_requested = 0;
  double fps = 0;  // frames received per second by one viewer
  double bare_fps = 0;
  double ratio = 0;  // fps / bare_fps
  double jpeg_bytes = 0;
  double server_cpu = 0;  // server CPU seconds per second (1.0 = one core)
  std::string error;
};

struct LatencyResult {
  Size size;
  int fps = 0;
  int changes = 0;  // answered
  int lost = 0;     // changes whose frame did not come in time
  double p50 = 0, p95 = 0, p99 = 0, min = 0, max = 0, mean = 0;  // ms
  std::string error;
};

struct CrowdPoint {  // a fan-out point (viewers of one room) or a rooms point
  int count = 0;     // viewers (fan-out) or rooms
  int connected = 0;
  double min_fps = 0, mean_fps = 0;
  double server_cpu = 0;    // CPU seconds per second
  double client_cpu = 0;    // the bench process (its viewers), CPU seconds per second
  std::size_t rss_kib = 0;  // server VmRSS at the end of the window
  std::string error;
};

struct IdleResult {
  double seconds = 0;
  double cpu_percent = 0;  // of one core
  std::size_t rss_kib = 0;
  std::string error;
};

// One viewer alone in its room at 640x480 / 30 fps: what it receives and costs the server.
struct ViewerCost {
  std::string mode;  // "jpeg", "binary" (frame states) or "json" (frame states)
  double fps = 0;
  double bytes_per_second = 0;  // received: JPEGs or frame states
  double message_bytes = 0;     // mean per frame
  double server_cpu = 0;        // CPU seconds per second
  std::string error;
};

// Browser rendering (docs/browser-rendering.md): a frame-state viewer against a JPEG viewer,
// a crowd of frame-state viewers, and change -> first frame state with that version.
struct BrowserResult {
  std::vector<ViewerCost> viewers;  // jpeg, binary, json
  CrowdPoint crowd;                 // browser_viewers of one animating room
  LatencyResult latency;
};

// A class of rooms, one viewer each, drawn by the server, then switched to the browser with
// POST /api/class/render (docs/classroom.md): what the switch saves the server.
struct ClassRenderResult {
  int rooms = 0;
  CrowdPoint server;     // JPEG viewers: frames/s each
  CrowdPoint browser;    // after the switch: frame states/s each
  double switch_ms = 0;  // the POST -> every viewer confirmed in browser mode
  std::string error;
};

struct SectionMemory {
  std::string section;
  std::size_t hwm_kib = 0;  // server VmHWM (peak RSS) of the section's server process
  std::string what;         // rooms x sizes it held
};

struct BenchResult {
  std::string machine;  // CPU model and count
  std::string gl_renderer;
  std::string lp_num_threads;  // LP_NUM_THREADS as seen ("" = Mesa's default)
  double load_start = 0, load_end = 0;
  double wall_seconds = 0;
  bool quick = false;
  double seconds = 0;
  std::vector<std::string> sections;  // those asked for (--sections): the others are not run
  bool ran(std::string_view section) const {
    return std::find(sections.begin(), sections.end(), section) != sections.end();
  }
  std::vector<BareResult> bare;
  std::vector<E2eResult> e2e;
  LatencyResult latency;
  std::vector<CrowdPoint> fanout;
  std::vector<CrowdPoint> rooms;
  BareResult sphere_reference;  // of the rooms section: one textured sphere, bare loop, 640x480
  IdleResult idle;
  BrowserResult browser;
  ClassRenderResult class_render;
  std::vector<SectionMemory> memory;
};

}  // namespace litstream::bench
