// Measures render + readback time per frame (what `litstream bench` reports): renders
// warm-up frames, then `frames` timed frames at advancing animation time.
#pragma once

#include "params/params.hpp"
#include "render/renderer.hpp"

namespace litstream::render {

struct RenderTiming {
  int width = 0, height = 0, frames = 0;
  double median_ms = 0, p90_ms = 0, mean_ms = 0, min_ms = 0, max_ms = 0;  // wall clock
  // Process CPU time per frame (all threads, llvmpipe's rasteriser threads included): what a
  // frame costs the machine, less disturbed than wall time when other work shares the cores.
  double cpu_ms = 0;
};

// Each timed frame is Renderer::render (draw + glReadPixels, which waits for the GPU).
RenderTiming measure_render(Renderer& renderer, const params::Params& params, int frames,
                            int warmup_frames = 5);

}  // namespace litstream::render
