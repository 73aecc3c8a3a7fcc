// The bare loop: render (draw), readback and JPEG encode of the default scene at one size,
// serially on this thread, without the server: what the machine can do.
#pragma once

#include <string>
#include <vector>

#include "bench/results.hpp"

namespace litstream::bench {

// Creates one renderer for all sizes; `gl_renderer` gets GL_RENDERER. Throws
// std::runtime_error when no EGL/GL context can be made.
std::vector<BareResult> run_bare_loop(const BenchOptions& options, std::string& gl_renderer);

// The same loop for one textured sphere (model "sphere") at 640x480: the yardstick of the
// rooms section, measured in the same run. Throws as run_bare_loop does.
BareResult run_sphere_reference(const BenchOptions& options);

}  // namespace litstream::bench
