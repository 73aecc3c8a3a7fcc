// Steps the bench's server sections share (see scenario_steps.hpp).
#include "bench/scenario_steps.hpp"

#include <algorithm>
#include <stdexcept>
#include <thread>

#include "bench/http_request.hpp"
#include "bench/stats.hpp"
#include "protocol/client_messages.hpp"

namespace litstream::bench {

using namespace std::chrono_literals;

double seconds_between(Clock::time_point a, Clock::time_point b) {
  return std::chrono::duration<double>(b - a).count();
}

void sleep_s(double s) { std::this_thread::sleep_for(std::chrono::duration<double>(s)); }

std::vector<std::string> server_args(const BenchOptions& o, int max_rooms) {
  return {"--max-fps",     std::to_string(o.max_fps),
          "--max-rooms",   std::to_string(max_rooms),
          "--max-viewers", std::to_string(std::max(400, o.browser_viewers + 20))};
}

// The stream.fps maximum the server accepts (its --max-fps), from /api/schema.
int server_max_fps(const ServerChild& server, int fallback) {
  const HttpReply r = http_get(server.port(), "/api/schema");
  if (r.status != 200) return fallback;
  const auto schema = json::parse(r.body, nullptr, false);
  try {
    return schema.at("properties").at("stream").at("properties").at("fps").at("maximum").get<int>();
  } catch (const std::exception&) {
    return fallback;
  }
}

std::string room_ws(const std::string& room) { return "/api/rooms/" + room + "/ws"; }

// Waits for the handshake and the first params message (the room's state on joining).
void join(Viewer& v, Clock::duration timeout) {
  const auto deadline = Clock::now() + timeout;
  if (!v.wait_open(deadline)) throw std::runtime_error("viewer did not connect: " + v.error());
  if (!v.wait_params_after(0, deadline))
    throw std::runtime_error("no params message on joining: " + v.error());
}

// Sends a params patch as a viewer would; returns its version once a frame with it arrived.
std::uint64_t configure(Viewer& v, const json& patch, Clock::duration timeout) {
  const auto deadline = Clock::now() + timeout;
  const std::uint64_t before = v.params_version();
  v.send_text(protocol::wire_text(protocol::ParamsRequest{patch}));
  const auto version = v.wait_params_after(before, deadline);
  if (!version) throw std::runtime_error("params change not confirmed: " + v.error());
  if (!v.wait_frame_version(*version, deadline))
    throw std::runtime_error("no frame with params version " + std::to_string(*version));
  return *version;
}

json stream_patch(int w, int h, int fps, int quality) {
  return {{"stream", {{"width", w}, {"height", h}, {"fps", fps}, {"quality", quality}}},
          {"animation", {{"playing", true}}}};
}

std::string with_stderr(const std::string& what, const ServerChild& server) {
  return what + " (server stderr tail: " + server.stderr_tail(600) + ")";
}

double warmup_seconds(const BenchOptions& o) { return o.quick ? 0.3 : 0.5; }

// Measures every viewer over one window; fills fps, CPU and memory of `p`. Returns the window.
std::pair<Clock::time_point, Clock::time_point> measure_window(
    const BenchOptions& o, const ServerChild& server,
    const std::vector<std::shared_ptr<Viewer>>& viewers, CrowdPoint& p) {
  sleep_s(warmup_seconds(o));
  const auto t0 = Clock::now();
  const double c0 = server.cpu_seconds();
  const double b0 = process_cpu_ms();
  sleep_s(o.seconds);
  const auto t1 = Clock::now();
  const double c1 = server.cpu_seconds();
  const double b1 = process_cpu_ms();
  const double dt = seconds_between(t0, t1);
  p.client_cpu = (b1 - b0) / 1e3 / dt;
  std::vector<double> fps;
  p.connected = 0;
  for (const auto& v : viewers) {
    fps.push_back(double(v->frames_between(t0, t1)) / dt);
    if (!v->failed()) ++p.connected;
  }
  p.min_fps = fps.empty() ? 0 : *std::min_element(fps.begin(), fps.end());
  p.mean_fps = mean(fps);
  p.server_cpu = (c1 - c0) / dt;
  p.rss_kib = server.rss_kib();
  return {t0, t1};
}

}  // namespace litstream::bench
