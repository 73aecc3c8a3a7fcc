// litstream-render-timing: prints render + readback time per frame for the default scene and
// a full-frame sphere at 640x480, 1280x720, 1920x1080 (until `litstream bench` exists).
// Usage: litstream-render-timing [FRAMES] [SHADER_DIR] [TEXTURE_DIR]
#include <cstdio>
#include <cstdlib>
#include <string>

#include "render/render_timing.hpp"

int main(int argc, char** argv) {
  using namespace litstream;
  const int frames = argc > 1 ? std::atoi(argv[1]) : 120;
  const std::string data = LITSTREAM_SOURCE_DATA_DIR;
  render::Renderer renderer({argc > 2 ? argv[2] : data + "/shaders", argc > 3 ? argv[3] : data + "/textures"});
  std::printf("%s\n", renderer.info().gl_renderer.c_str());
  const int sizes[][2] = {{640, 480}, {1280, 720}, {1920, 1080}};
  for (const bool full_sphere : {false, true}) {
    for (const auto& size : sizes) {
      params::Params p;
      if (full_sphere) {  // the sphere (radius 1.5) fills the frame from 2.5 away
        p.model = "sphere";
        p.camera.distance = 2.5;
        p.light.marker = false;
      }
      p.stream.width = size[0];
      p.stream.height = size[1];
      const render::RenderTiming t = render::measure_render(renderer, p, frames);
      std::printf("%-12s %4dx%-4d frames=%d median=%.2f ms p90=%.2f mean=%.2f min=%.2f cpu=%.2f ms/frame\n",
                  full_sphere ? "full-sphere" : "default", t.width, t.height, t.frames,
                  t.median_ms, t.p90_ms, t.mean_ms, t.min_ms, t.cpu_ms);
    }
  }
  return 0;
}
