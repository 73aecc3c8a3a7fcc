// The bench's scale section (see scenarios.hpp): each point a fresh server and a crowd of epoll
// viewers, with /healthz polled from the first connect to the end of the window.
#include <algorithm>
#include <atomic>
#include <numeric>
#include <stdexcept>
#include <thread>

#include "bench/epoll_crowd.hpp"
#include "bench/http_request.hpp"
#include "bench/scenarios.hpp"
#include "bench/server_child.hpp"
#include "bench/stats.hpp"
#include "protocol/client_messages.hpp"

namespace litstream::bench {

namespace {

using namespace std::chrono_literals;
using SteadyClock = std::chrono::steady_clock;

void sleep_s(double s) { std::this_thread::sleep_for(std::chrono::duration<double>(s)); }

// GET /healthz every 50 ms on a thread of its own, until destroyed: each answer's latency (a
// request with no answer within 5 s counts as 5000 ms).
class HealthzPoller {
 public:
  explicit HealthzPoller(std::uint16_t port)
      : thread_([this, port] {
          while (!stop_) {
            const auto t0 = SteadyClock::now();
            const HttpReply r = http_get(port, "/healthz");
            const double ms =
                r.status == 200
                    ? std::chrono::duration<double, std::milli>(SteadyClock::now() - t0).count()
                    : 5000.0;
            ms_.push_back(ms);
            std::this_thread::sleep_for(50ms);
          }
        }) {}
  // Stops polling; the latencies measured.
  std::vector<double> finish() {
    stop_ = true;
    if (thread_.joinable()) thread_.join();
    return ms_;
  }
  ~HealthzPoller() { finish(); }

 private:
  std::atomic<bool> stop_{false};
  std::vector<double> ms_;  // the poller thread's until finish()
  std::thread thread_;
};

std::vector<CrowdViewer> crowd_of(const std::string& mode, int viewers, int rooms) {
  const std::string view =
      mode == "browser"
          ? protocol::wire_text(protocol::ViewRequest{protocol::Renderer::Browser, std::nullopt})
          : "";
  std::vector<CrowdViewer> out;
  for (int i = 0; i < viewers; ++i)
    out.push_back({"/api/rooms/scale-" + std::to_string(i % rooms) + "/ws", view});
  return out;
}

// Until every viewer received a message (or the deadline): the crowd is streaming.
bool wait_streaming(const EpollCrowd& crowd, SteadyClock::time_point deadline) {
  while (SteadyClock::now() < deadline) {
    const auto f = crowd.frames();
    if (std::all_of(f.begin(), f.end(), [](std::uint32_t n) { return n > 0; })) return true;
    sleep_s(0.05);
  }
  return false;
}

// Every viewer of `crowd` upgraded (within 30 s) and streaming; its connect + upgrade time
// added to `p`. Viewers that did not upgrade in time are said in `p.error` and measured anyway,
// at 0 messages/s (so a crowd the server cannot take in still gets its figures).
void join_all(const EpollCrowd& crowd, ScalePoint& p) {
  const auto start = SteadyClock::now();
  if (!crowd.wait_upgraded(start + 30s)) {
    p.upgrade_s += std::chrono::duration<double>(SteadyClock::now() - start).count();
    p.error += std::to_string(crowd.upgraded()) + " of " + std::to_string(crowd.size()) +
               " upgraded within 30 s" +
               (crowd.first_error().empty() ? "" : " (" + crowd.first_error() + ")") + "; ";
    return;
  }
  p.upgrade_s += crowd.upgrade_seconds();
  if (!wait_streaming(crowd, SteadyClock::now() + 15s))
    throw std::runtime_error("a viewer received nothing in 15 s " + crowd.first_error());
}

// Rates, cores and µs per message over one window of `seconds`.
void measure(const std::vector<const EpollCrowd*>& crowds, const ServerChild& server,
             double seconds, ScalePoint& p) {
  const auto frames = [&] {
    std::vector<std::uint32_t> all;
    for (const auto* c : crowds) {
      const auto f = c->frames();
      all.insert(all.end(), f.begin(), f.end());
    }
    return all;
  };
  const auto f0 = frames();
  const double c0 = server.cpu_seconds(), b0 = process_cpu_ms();
  const auto t0 = SteadyClock::now();
  sleep_s(seconds);
  const auto f1 = frames();
  const double c1 = server.cpu_seconds(), b1 = process_cpu_ms();
  const double dt = std::chrono::duration<double>(SteadyClock::now() - t0).count();
  std::vector<double> rates;
  double messages = 0;
  for (std::size_t i = 0; i < f1.size(); ++i) {
    rates.push_back((f1[i] - f0[i]) / dt);
    messages += f1[i] - f0[i];
  }
  p.min_rate = percentile(rates, 0);
  p.median_rate = percentile(rates, 50);
  p.server_cpu = (c1 - c0) / dt;
  p.client_cpu = (b1 - b0) / 1e3 / dt;
  p.us_per_message = messages > 0 ? (c1 - c0) * 1e6 / messages : 0;
  p.rss_kib = server.rss_kib();
}

ScalePoint run_point(const BenchOptions& o, const std::string& mode, int viewers, int rooms) {
  ScalePoint p;
  p.mode = mode;
  p.viewers = viewers;
  p.rooms = rooms;
  ServerChild server(o.server_exe,
                     {"--max-fps", std::to_string(o.max_fps), "--max-rooms",
                      std::to_string(rooms + 1), "--max-viewers", std::to_string(viewers + 50)});
  try {
    HealthzPoller healthz(server.port());
    // One viewer per room first: the rooms' own memory is in the baseline, then the rest join.
    auto crowd = crowd_of(mode, viewers, rooms);
    EpollCrowd first(server.port(), {crowd.begin(), crowd.begin() + rooms});
    join_all(first, p);
    p.rss_start_kib = server.rss_kib();
    EpollCrowd rest(server.port(), {crowd.begin() + rooms, crowd.end()});
    join_all(rest, p);
    sleep_s(o.quick ? 0.3 : 1.0);
    measure({&first, &rest}, server, o.seconds, p);
    const auto ms = healthz.finish();
    p.healthz_p50_ms = percentile(ms, 50);
    p.healthz_max_ms = percentile(ms, 100);
    const std::size_t ended = first.ended() + rest.ended();
    p.upgraded = int(first.upgraded() + rest.upgraded() - ended);
    if (viewers > rooms)
      p.rss_per_viewer_kib = (double(p.rss_kib) - double(p.rss_start_kib)) / (viewers - rooms);
    if (ended > 0)
      p.error =
          std::to_string(ended) + " viewers ended: " + first.first_error() + rest.first_error();
  } catch (const std::exception& e) {
    p.error = std::string(e.what()) + " (server stderr tail: " + server.stderr_tail(400) + ")";
  }
  return p;
}

}  // namespace

ScaleResult run_scale(const BenchOptions& o) {
  EpollCrowd::raise_fd_limit();  // before the servers start: they inherit it
  ScaleResult r;
  for (const auto& [viewers, rooms] : o.scale_browser)
    r.points.push_back(run_point(o, "browser", viewers, rooms));
  for (const int viewers : o.scale_jpeg) r.points.push_back(run_point(o, "jpeg", viewers, 1));
  return r;
}

}  // namespace litstream::bench
