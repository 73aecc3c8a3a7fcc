// The shader section of the bench (see scenarios.hpp, run_shader): a room's own shader, what
// applying one costs its room and what it costs the others.
#include <atomic>
#include <fstream>
#include <mutex>
#include <sstream>
#include <stdexcept>
#include <thread>

#include "bench/http_request.hpp"
#include "bench/scenario_steps.hpp"
#include "bench/scenarios.hpp"
#include "bench/stats.hpp"

namespace litstream::bench {

namespace {

using namespace std::chrono_literals;

constexpr int kLoadRooms = 8;
constexpr auto kApplyEvery = 2s;

// A student's edit of the lecture's lighting: the lecture's whole equation, scaled by
// `scale`. Each scale is a new text, so every program is checked, probed and built anew, at
// the lecture's own cost.
class ScaledLighting {
 public:
  explicit ScaledLighting(const std::string& data_dir) {
    std::ifstream in(data_dir + "/shaders/lighting.glsl", std::ios::binary);
    std::ostringstream text;
    text << in.rdbuf();
    lecture_ = text.str();
    const std::string entry = "vec3 lightWeighting(vec3 positionEye, vec3 normalEye) {";
    const auto at = lecture_.find(entry);
    if (at == std::string::npos)
      throw std::runtime_error("no lightWeighting in " + data_dir + "/shaders/lighting.glsl");
    lecture_.replace(at, entry.size(), "vec3 lectureWeighting(vec3 positionEye, vec3 normalEye) {");
  }
  std::string operator()(double scale) const {
    return lecture_ +
           "\nvec3 lightWeighting(vec3 positionEye, vec3 normalEye) {\n"
           "  return " +
           std::to_string(scale) + " * lectureWeighting(positionEye, normalEye);\n}\n";
  }

 private:
  std::string lecture_;
};

HttpReply put_lighting(const ServerChild& server, const std::string& room,
                       const std::string& source) {
  return http_request(
      server.port(),
      {"PUT", "/api/rooms/" + room + "/shader", json{{"lighting", source}}.dump(), ""}, 30s);
}

double ms_since(Clock::time_point start) {
  return std::chrono::duration<double, std::milli>(Clock::now() - start).count();
}

// When the first frame after `after` reached `v`, waiting until `deadline`.
std::optional<Clock::time_point> first_frame_after(const Viewer& v, Clock::time_point after,
                                                   Clock::time_point deadline) {
  while (Clock::now() < deadline && !v.finished()) {
    for (const auto& a : v.arrivals())
      if (a.at > after) return a.at;
    std::this_thread::sleep_for(1ms);
  }
  return std::nullopt;
}

// PUT -> answer and PUT -> first frame, in a paused 640x480 room (so that the first frame
// after the PUT is the one drawn with the new shader).
void measure_applies(const BenchOptions& o, const ServerChild& server, const ScaledLighting& src,
                     ShaderResult& r) {
  ViewerPool pool;
  auto v = pool.add(server.port(), room_ws("lab"));
  join(*v);
  json paused = stream_patch(640, 480, 30, o.quality);
  paused["animation"]["playing"] = false;
  configure(*v, paused);
  std::vector<double> answered, drawn;
  for (int i = 0; i < o.shader_applies; ++i) {
    sleep_s(0.2);  // the last one's frames are in
    const auto start = Clock::now();
    const HttpReply reply = put_lighting(server, "lab", src(0.5 + 0.001 * i));
    if (reply.status != 200)
      throw std::runtime_error("PUT of a good shader: HTTP " + std::to_string(reply.status) + " " +
                               reply.body.substr(0, 300));
    answered.push_back(ms_since(start));
    const auto frame = first_frame_after(*v, start, Clock::now() + 10s);
    if (!frame) throw std::runtime_error("no frame within 10 s of an applied shader");
    drawn.push_back(std::chrono::duration<double, std::milli>(*frame - start).count());
  }
  r.applies = int(answered.size());
  r.answer_p50 = percentile(answered, 50);
  r.answer_p90 = percentile(answered, 90);
  r.answer_max = percentile(answered, 100);
  r.frame_p50 = percentile(drawn, 50);
  r.frame_p90 = percentile(drawn, 90);
  r.frame_max = percentile(drawn, 100);
  pool.close_all(3000ms);
}

// What every applying room's thread tells: each PUT's status and time.
struct PutLog {
  std::mutex mutex;
  std::vector<double> ms;
  int applied = 0, busy = 0, other = 0;
  void add(int status, double took) {
    std::lock_guard lock(mutex);
    ms.push_back(took);
    (status == 200 ? applied : status == 503 ? busy : other)++;
  }
};

// 8 rooms, each watched, each applying a new shader every 2 s (spread over the 2 s), while
// one more watched room applies nothing: its rate before and during.
void measure_load(const BenchOptions& o, const ServerChild& server, const ScaledLighting& src,
                  ShaderResult& r) {
  ViewerPool pool;
  auto watched = pool.add(server.port(), room_ws("watched"));
  join(*watched);
  configure(*watched, stream_patch(640, 480, 30, o.quality));
  std::vector<std::shared_ptr<Viewer>> applying;
  for (int k = 0; k < kLoadRooms; ++k) {
    applying.push_back(pool.add(server.port(), room_ws("lab-" + std::to_string(k))));
    join(*applying.back());
    configure(*applying.back(), stream_patch(640, 480, 30, o.quality));
  }
  r.load_rooms = kLoadRooms;
  r.watched_before.count = 1;
  measure_window(o, server, {watched}, r.watched_before);

  std::atomic<bool> stop{false};
  PutLog log;
  std::vector<std::thread> students;
  for (int k = 0; k < kLoadRooms; ++k)
    students.emplace_back([&, k] {
      std::this_thread::sleep_for(kApplyEvery * k / kLoadRooms);
      for (int i = 0; !stop.load(); ++i) {
        const auto start = Clock::now();
        const auto reply =
            put_lighting(server, "lab-" + std::to_string(k), src(0.5 + 0.001 * (k * 1000 + i)));
        log.add(reply.status, ms_since(start));
        std::this_thread::sleep_until(start + kApplyEvery);
      }
    });
  BenchOptions window = o;
  window.seconds = o.shader_load_seconds;
  r.load_seconds = o.shader_load_seconds;
  r.watched_during.count = 1;
  const auto [t0, t1] = measure_window(window, server, {watched}, r.watched_during);
  stop = true;
  for (auto& t : students) t.join();
  r.applying.count = kLoadRooms;
  std::vector<double> fps;
  for (const auto& v : applying) {
    fps.push_back(double(v->frames_between(t0, t1)) / seconds_between(t0, t1));
    if (!v->failed()) ++r.applying.connected;
  }
  r.applying.min_fps = *std::min_element(fps.begin(), fps.end());
  r.applying.mean_fps = mean(fps);
  r.puts_applied = log.applied;
  r.puts_busy = log.busy;
  r.puts_other = log.other;
  r.put_p50 = percentile(log.ms, 50);
  r.put_max = percentile(log.ms, 100);
  pool.close_all(3000ms);
}

}  // namespace

ShaderResult run_shader(const BenchOptions& o, std::vector<SectionMemory>& memory) {
  ShaderResult r;
  ServerChild server(o.server_exe, server_args(o, kLoadRooms + 4));
  try {
    const ScaledLighting src(o.data_dir);
    measure_applies(o, server, src, r);
    measure_load(o, server, src, r);
  } catch (const std::exception& e) {
    r.error = with_stderr(e.what(), server);
  }
  memory.push_back(
      {"shader", server.hwm_kib(),
       std::to_string(kLoadRooms + 1) + " rooms at 640x480, 1 viewer each, 8 applying shaders"});
  return r;
}

}  // namespace litstream::bench
