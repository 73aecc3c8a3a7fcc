// Frame timing loop and its statistics (see render_timing.hpp).
#include "render/render_timing.hpp"

#include <algorithm>
#include <chrono>
#include <numeric>
#include <vector>

#include <time.h>

namespace litstream::render {

namespace {
double process_cpu_ms() {
  timespec ts{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return double(ts.tv_sec) * 1e3 + double(ts.tv_nsec) / 1e6;
}
}  // namespace

RenderTiming measure_render(Renderer& renderer, const params::Params& params, int frames,
                            int warmup_frames) {
  RgbaFrame frame;
  const double dt = 1.0 / params.stream.fps;
  double t = 0;
  for (int i = 0; i < warmup_frames; ++i, t += dt) renderer.render(params, t, frame);
  std::vector<double> ms(static_cast<std::size_t>(std::max(frames, 1)));
  const double cpu_start = process_cpu_ms();
  for (double& m : ms) {
    const auto start = std::chrono::steady_clock::now();
    renderer.render(params, t, frame);
    m = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
    t += dt;
  }
  const double cpu_total = process_cpu_ms() - cpu_start;
  RenderTiming r{params.stream.width, params.stream.height, int(ms.size())};
  r.cpu_ms = cpu_total / double(ms.size());
  r.mean_ms = std::accumulate(ms.begin(), ms.end(), 0.0) / double(ms.size());
  std::sort(ms.begin(), ms.end());
  r.median_ms = ms.size() % 2 ? ms[ms.size() / 2] : (ms[ms.size() / 2 - 1] + ms[ms.size() / 2]) / 2;
  r.p90_ms = ms[std::min(ms.size() - 1, ms.size() * 9 / 10)];
  r.min_ms = ms.front();
  r.max_ms = ms.back();
  return r;
}

}  // namespace litstream::render
