// What `litstream bench` measures and its options: plain structs, filled by bare_loop.cpp and
// scenarios.cpp, printed and written as JSON by report.cpp.
#pragma once

#include <algorithm>
#include <cstddef>
#include <iterator>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace litstream::bench {

// Every section --sections may name, in the order they run (rooms includes idle).
inline constexpr std::string_view kSections[] = {"bare",    "e2e",   "latency", "fanout", "rooms",
                                                 "browser", "class", "links",   "scale",  "shader"};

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
  // The scale section: browser-mode viewers across rooms ({viewers, rooms}), then JPEG viewers
  // of one room (1 first: the ratios are to it). --quick scales the counts down.
  std::vector<std::pair<int, int>> scale_browser{{1000, 40}, {2000, 80}, {5000, 200}};
  std::vector<int> scale_jpeg{1, 100, 500};
  int shader_applies = 20;  // of the shader section: PUT -> first frame, one after another
  double shader_load_seconds = 10.0;  // of its 8 rooms applying a shader every 2 s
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

// One viewer of the links section (docs/performance.md, "Quality per link"): behind the pacing
// relay, or unshaped, beside the others in one room at 640x480 / 30 fps.
struct LinkViewer {
  std::string link;       // "2 Mbit/s + 40 ms", "10 Mbit/s + 20 ms", "unshaped"
  double fps = 0;         // frames received a second, from 2 s after joining to the end
  double settle_s = 0;    // joining -> its last tier change in the window (0: none)
  std::string tier;       // at the end of the window
  int changes = 0;        // tier changes in the window
  int ups = 0;            // of them, steps up (each a try that may fall back: an oscillation)
  double full_share = 0;  // of its frames, at the full tier
  double bytes_per_frame = 0;
};

// What the small tier costs made either way, from the same full frame (ms per frame).
struct SmallTierCost {
  double full_ms = 0;  // the full tier's encode, for scale
  double box_ms = 0;   // 2x2 box downscale of the RGBA, then encode (what the server does)
  double dct_ms = 0;   // TurboJPEG's DCT scaling: decode the full JPEG at 1/2, then encode
  double box_bytes = 0, dct_bytes = 0;
};

struct LinksResult {
  double seconds = 0;               // the measuring window
  std::vector<LinkViewer> viewers;  // unshaped, 2 Mbit/s, 10 Mbit/s
  // Encode time of the tiers beyond the full one, per full encode, in the window; and what
  // was encoded of them while only the unshaped viewer watched (0 is the target).
  double added_encode = 0;
  double lighter_frames = 0, small_frames = 0, full_frames = 0;  // in the window
  double extra_when_all_full = -1;
  SmallTierCost small;
  // A drag while paused, at 10 changes a second from the 2 Mbit/s viewer: change -> its frame
  // there, the tier of those frames, then the still that follows the last change.
  int drag_changes = 0, drag_lost = 0;
  double drag_p50 = 0, drag_p95 = 0;
  std::string drag_tier;
  double still_ms = 0;  // last change -> the still's arrival (0: none came)
  std::string still_tier;
  std::string error;
};

// One point of the scale section (docs/performance.md, "The cost of one more viewer"): a fresh
// server, `viewers` epoll viewers across `rooms` rooms, in browser mode or JPEG.
struct ScalePoint {
  std::string mode;  // "browser" (frame states) or "jpeg"
  int viewers = 0, rooms = 0;
  int upgraded = 0;           // of them, upgraded and still open at the end of the window
  double upgrade_s = 0;       // connect -> last upgrade: one per room first, then the rest
  double healthz_max_ms = 0;  // GET /healthz, polled while they connected, upgraded and streamed
  double healthz_p50_ms = 0;
  double min_rate = 0, median_rate = 0;  // messages/s each, over the window
  double server_cpu = 0;                 // CPU seconds per second
  double client_cpu = 0;                 // the bench process (the epoll thread)
  double us_per_message = 0;             // server CPU / messages received by every viewer
  // Server VmRSS in the window, and with one viewer per room (the rooms' own memory); the
  // growth per viewer beyond those: (rss - rss_start) / (viewers - rooms).
  std::size_t rss_kib = 0, rss_start_kib = 0;
  double rss_per_viewer_kib = 0;
  std::string error;
};

struct ScaleResult {
  std::vector<ScalePoint> points;
};

// A room's own shader (docs/api.md, "A room's own shader"): how long a PUT takes to its
// answer and to the first frame drawn with it, and what a watched room keeps while 8 other
// rooms, each watched too, apply a new shader every 2 s.
struct ShaderResult {
  int applies = 0;  // PUT -> first frame runs, at 640x480, paused
  double answer_p50 = 0, answer_p90 = 0, answer_max = 0;  // ms
  double frame_p50 = 0, frame_p90 = 0, frame_max = 0;     // ms, to the first frame with it
  int load_rooms = 8;
  double load_seconds = 0;
  CrowdPoint watched_before, watched_during;            // the room that applies nothing
  CrowdPoint applying;                                  // the 8 rooms' viewers, in the same window
  int puts_applied = 0, puts_busy = 0, puts_other = 0;  // 200, 503, anything else
  double put_p50 = 0, put_max = 0;                      // ms, PUT -> its answer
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
  LinksResult links;
  ScaleResult scale;
  ShaderResult shader;
  std::vector<SectionMemory> memory;
};

}  // namespace litstream::bench
