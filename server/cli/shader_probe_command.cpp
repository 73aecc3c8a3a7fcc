// `litstream shader-probe --shaders DIR`: the child the server runs for a room's new shader
// (shader/probe_child.hpp). Reads {"lighting","deform"} on stdin, makes its own renderer on
// the EGL path the server's takes, and for every variant builds the program, draws it and the
// lecture's at 64x64 and times both; prints its steps and a verdict as JSON lines on stdout.
// Internal: not for people, not in the usage text.

#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdlib>
#include <iostream>
#include <iterator>
#include <string>
#include <thread>
#include <vector>

#include "cli/commands.hpp"
#include "render/renderer.hpp"
#include "shader/probe_child.hpp"
#include "shader/task_times.hpp"

namespace litstream::cli {

namespace {

using shader::ProbeVerdict;
using Outcome = ProbeVerdict::Outcome;

void step(const std::string& what) { std::cout << shader::probe_step_line(what) << std::flush; }

// Test-only faults (kProbeFaultEnv): what a driver could do to the child.
void injected_fault() {
  const char* fault = std::getenv(shader::kProbeFaultEnv);
  if (!fault) return;
  const std::string f = fault;
  if (f == "hang")  // asleep, as in a driver waiting on a hung GPU
    for (;;) std::this_thread::sleep_for(std::chrono::hours(1));
  if (f == "spin")  // busy, as llvmpipe drawing a shader that never ends
    for (std::atomic<unsigned long> i = 0;; i.fetch_add(1, std::memory_order_relaxed)) {
    }
  if (f == "crash") {  // as a driver's crash: no handler in between (a sanitizer's has one)
    std::signal(SIGSEGV, SIG_DFL);
    std::raise(SIGSEGV);
  }
  if (f == "memory") {
    std::vector<std::vector<char>> hog;
    for (;;) hog.emplace_back(std::size_t(64) << 20, char(1));  // until RLIMIT_AS: bad_alloc
  }
}

// The least of a program's frames: the first ones may still compile (llvmpipe builds a
// shader's machine code per state on first use), and on a GPU another process's work only
// ever adds to a frame's time.
double fastest(const std::vector<double>& v) {
  return v.empty() ? 0.0 : *std::min_element(v.begin(), v.end());
}

params::Params probe_params(std::size_t variant) {
  params::Params p;  // the defaults: a built-in texture, no file
  p.stream.width = shader::kProbeSize;
  p.stream.height = shader::kProbeSize;
  p.shading = variant & 2 ? "fragment" : "vertex";
  p.material.specular_model = variant & 1 ? "blinn" : "phong";
  return p;
}

// The lecture's program of every variant, drawn once: compiled to machine code (llvmpipe),
// the mesh and texture uploaded.
void warm_up(render::Renderer& renderer) {
  render::RgbaFrame frame;
  for (std::size_t v = 0; v < shader::kSceneVariants; ++v)
    renderer.render(probe_params(v), 1.0, frame, nullptr);
}

// Draws one probe frame and says what it cost (ProbeTiming): the CPU time of this process's
// threads where the renderer is software (llvmpipe draws on them; load from other processes
// only delays them, and timing to glFinish then measured the scheduler, up to 16 ms a frame
// for either program), else the time to glFinish (the draw is on the GPU).
class FrameCost {
 public:
  explicit FrameCost(render::Renderer& renderer)
      : renderer_(renderer), cpu_(is_software(renderer.info().gl_renderer)) {}
  bool cpu() const { return cpu_; }
  double draw(const params::Params& p, double t, render::RgbaFrame& frame,
              const shader::SceneShader* shader) {
    const auto before = shader::task_times(::getpid());
    renderer_.render(p, t, frame, shader);
    if (!cpu_) return renderer_.last_times().draw_ms;
    const auto ran = shader::task_times(::getpid()).ran - before.ran;
    return std::chrono::duration<double, std::milli>(ran).count();
  }

 private:
  static bool is_software(const std::string& gl_renderer) {
    for (const char* name : {"llvmpipe", "softpipe", "SwiftShader"})
      if (gl_renderer.find(name) != std::string::npos) return true;
    return false;
  }
  render::Renderer& renderer_;
  const bool cpu_;
};

ProbeVerdict probe(render::Renderer& renderer, const shader::SceneShader& own) {
  ProbeVerdict verdict;
  render::RgbaFrame frame;
  FrameCost cost(renderer);
  verdict.cpu_cost = cost.cpu();
  for (std::size_t v = 0; v < shader::kSceneVariants; ++v) {
    verdict.variant = v;
    step("building the " + shader::variant_name(v) + " variant");
    try {
      renderer.prepare_shader(own, v);
    } catch (const shader::ShaderCompileError& e) {
      verdict.outcome = Outcome::CompileError;
      verdict.file = e.file();
      verdict.line = e.line();
      verdict.log = e.log();
      verdict.vertex = e.vertex();
      return verdict;
    } catch (const std::exception& e) {
      verdict.outcome = Outcome::LinkError;
      verdict.message = e.what();
      return verdict;
    }
    step("drawing the " + shader::variant_name(v) + " variant");
    const params::Params p = probe_params(v);
    std::vector<double> own_ms, lecture_ms;
    try {
      if (v == 0) injected_fault();
      renderer.render(p, 1.0, frame, &own);  // its first frame compiles it (llvmpipe): not timed
      for (int i = 0; i < shader::kProbeFrames; ++i) {  // interleaved: the same load for both
        own_ms.push_back(cost.draw(p, 1.0 + 0.1 * i, frame, &own));
        lecture_ms.push_back(cost.draw(p, 1.0 + 0.1 * i, frame, nullptr));
      }
    } catch (const std::exception& e) {  // e.g. std::bad_alloc at the memory limit
      verdict.outcome = Outcome::Crashed;
      verdict.message =
          "the GL driver failed to draw the " + shader::variant_name(v) + " variant: " + e.what();
      return verdict;
    }
    verdict.timings.push_back({v, fastest(lecture_ms), fastest(own_ms)});
  }
  verdict.outcome = Outcome::Drawn;
  return verdict;
}

}  // namespace

int run_shader_probe(int argc, char** argv) {
  std::string shader_dir;
  for (int i = 1; i + 1 < argc; ++i)
    if (std::string(argv[i]) == "--shaders") shader_dir = argv[i + 1];
  if (shader_dir.empty()) {
    std::cerr << "litstream shader-probe: --shaders DIR is required (the server runs this)\n";
    return 2;
  }
  ProbeVerdict verdict;
  try {
    // All that does not depend on the shader first: the server starts this child ahead of
    // its shader, and the deadline counts from when it hands the shader over.
    step(shader::kStepRenderer);
    render::Renderer renderer(render::RendererOptions{shader_dir, {}});
    step(shader::kStepLecture);
    warm_up(renderer);
    if (const char* f = std::getenv(shader::kProbeFaultEnv); f && std::string(f) == "hang-start")
      for (;;) std::this_thread::sleep_for(std::chrono::hours(1));
    step(shader::kStepReady);
    const std::string input(std::istreambuf_iterator<char>(std::cin), {});
    const auto own = shader::parse_probe_input(input);
    verdict = probe(renderer, own);
  } catch (const std::exception& e) {
    verdict.outcome = Outcome::Unavailable;
    verdict.message = e.what();
  }
  std::cout << shader::probe_verdict_line(verdict) << std::flush;
  // What the driver's threads would do at exit is of no use here, and it may be slow.
  std::_Exit(0);
}

}  // namespace litstream::cli
