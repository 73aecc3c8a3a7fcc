// The bare render/readback/encode loop (see bare_loop.hpp).
#include "bench/bare_loop.hpp"

#include <chrono>

#include "bench/stats.hpp"
#include "encode/jpeg_encoder.hpp"
#include "params/params.hpp"
#include "render/renderer.hpp"

namespace litstream::bench {

namespace {

using Clock = std::chrono::steady_clock;

double ms_since(Clock::time_point a, Clock::time_point b) {
  return std::chrono::duration<double, std::milli>(b - a).count();
}

StageStats stats(const std::vector<double>& ms) {
  return StageStats{percentile(ms, 50), percentile(ms, 99), mean(ms)};
}

}  // namespace

namespace {

// Times `p` (size, quality and scene as given) for the bare loop's window.
BareResult measure(render::Renderer& renderer, encode::JpegEncoder& encoder,
                   const params::Params& p, const BenchOptions& options) {
  render::RgbaFrame rgba;
  std::vector<std::uint8_t> jpeg;
  const double dt = 1.0 / 30.0;
  double t = 0;
  for (int i = 0; i < 10; ++i, t += dt) {  // warm-up: buffers, caches, shader variants
    renderer.render(p, t, rgba);
    encoder.encode(rgba.pixels.data(), rgba.width, rgba.height, p.stream.quality, true, jpeg);
  }
  std::vector<double> draw, readback, enc, total;
  double bytes = 0;
  const double cpu0 = process_cpu_ms();
  const auto start = Clock::now();
  const auto limit = std::chrono::duration<double>(options.bare_seconds);
  while ((Clock::now() - start < limit || total.size() < 30) &&
         int(total.size()) < options.bare_max_frames) {
    const auto a = Clock::now();
    renderer.render(p, t, rgba);
    const auto b = Clock::now();
    encoder.encode(rgba.pixels.data(), rgba.width, rgba.height, p.stream.quality, true, jpeg);
    const auto c = Clock::now();
    draw.push_back(renderer.last_times().draw_ms);
    readback.push_back(renderer.last_times().readback_ms);
    enc.push_back(ms_since(b, c));
    total.push_back(ms_since(a, c));
    bytes += double(jpeg.size());
    t += dt;
  }
  const double wall_ms = ms_since(start, Clock::now());
  const double cpu = process_cpu_ms() - cpu0;
  BareResult r;
  r.size = {p.stream.width, p.stream.height};
  r.frames = int(total.size());
  r.split = true;
  r.draw = stats(draw);
  r.readback = stats(readback);
  r.encode = stats(enc);
  r.total = stats(total);
  r.jpeg_bytes = bytes / r.frames;
  r.fps = r.frames / (wall_ms / 1e3);
  r.cpu_ms = cpu / r.frames;
  return r;
}

params::Params scene_at(const Size& size, int quality) {
  params::Params p;  // the default scene, as a new room shows it
  p.stream.width = size.width;
  p.stream.height = size.height;
  p.stream.quality = quality;
  return p;
}

}  // namespace

std::vector<BareResult> run_bare_loop(const BenchOptions& options, std::string& gl_renderer) {
  const std::string& data = options.data_dir;
  render::Renderer renderer({data + "/shaders", data + "/textures"});
  gl_renderer = renderer.info().gl_renderer;
  encode::JpegEncoder encoder;
  std::vector<BareResult> out;
  for (const Size& size : options.sizes)
    out.push_back(measure(renderer, encoder, scene_at(size, options.quality), options));
  return out;
}

BareResult run_sphere_reference(const BenchOptions& options) {
  const std::string& data = options.data_dir;
  render::Renderer renderer({data + "/shaders", data + "/textures"});
  encode::JpegEncoder encoder;
  params::Params p = scene_at({640, 480}, options.quality);
  p.model = "sphere";
  return measure(renderer, encoder, p, options);
}

}  // namespace litstream::bench
