// The shader probe: a room's new shader compiled, linked and drawn in every variant the
// renderer builds, beside the lecture's, in a child process (`litstream shader-probe`, the
// server's own binary) that is killed at a deadline and capped in memory and CPU. A driver
// that hangs, crashes or runs out of memory on a student's source takes only the child with
// it. The child also times the new program against the lecture's (the cost check). This file:
// the child's input and output format, the server's side that runs it, and the verdict.
#pragma once

#include <chrono>
#include <cstddef>
#include <filesystem>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "shader/scene_shader.hpp"

namespace litstream::shader {

inline constexpr int kProbeSize = 64;     // the probe frame is kProbeSize x kProbeSize
inline constexpr int kProbeFrames = 9;    // timed frames of each program, per variant (fastest)
inline constexpr double kCostFactor = 4;  // the default refusal: over 4x the lecture's time
// Test-only: "hang", "spin", "crash" or "memory" makes the child do that when it draws the
// shader, "hang-start" hang before it is ready for it (docs/reliability.md).
// The child's steps before it reads the shader (the rest name the variant).
inline constexpr const char* kStepRenderer = "making a renderer";
inline constexpr const char* kStepLecture = "drawing the lecture's programs";
// Its last step before the shader: the deadline counts from this line on.
inline constexpr const char* kStepReady = "waiting for the shader";
inline constexpr const char* kProbeFaultEnv = "LITSTREAM_PROBE_FAULT";

// Sanitizer builds (CI's, scripts/sanitize.sh) reserve terabytes of address space for their
// shadow memory at start: there the probe has no address-space limit (its deadline and CPU
// limit still hold).
#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
inline constexpr bool kSanitizedBuild = true;
#elif defined(__has_feature)
#if __has_feature(address_sanitizer) || __has_feature(thread_sanitizer)
inline constexpr bool kSanitizedBuild = true;
#else
inline constexpr bool kSanitizedBuild = false;
#endif
#else
inline constexpr bool kSanitizedBuild = false;
#endif

// What the server runs the child with.
struct ProbeOptions {
  std::filesystem::path program;     // the litstream binary (/proc/self/exe)
  std::filesystem::path shader_dir;  // the lecture's shaders, as the server's renderer has them
  std::chrono::milliseconds deadline{5000};  // from the child's kStepReady on
  // A child's start (its renderer, the lecture's programs), before the deadline counts: on a
  // busy server it may take a while, and it is no verdict on the shader.
  std::chrono::milliseconds ready_limit{30000};
  // Address space (0: no limit): llvmpipe needed under 512 MiB for these probes.
  std::size_t memory_bytes = kSanitizedBuild ? 0 : std::size_t(1) << 30;
  unsigned cpu_seconds = 20;  // every thread of the child together
};

// One variant's cost, the least of kProbeFrames frames, milliseconds: on a software renderer
// (llvmpipe: the draw runs on the child's own threads) the CPU time of the child's threads per
// frame, which other processes cannot change; on a GPU the time to glFinish.
struct ProbeTiming {
  std::size_t variant = 0;
  double lecture_ms = 0.0;
  double own_ms = 0.0;
};

struct ProbeVerdict {
  enum class Outcome {
    Drawn,         // every variant built and drawn: `timings`
    CompileError,  // the driver refused variant `variant`: file/line/log/vertex
    LinkError,     // the driver refused to link variant `variant`: `message`
    TimedOut,      // killed at the deadline, during `step`
    Crashed,       // ended by a signal or an unexpected exit, during `step`: `message`
    Unavailable,   // the probe could not run at all (no renderer, no binary): `message`
  };
  Outcome outcome = Outcome::Unavailable;
  bool cpu_cost = false;  // the timings are CPU time (a software renderer), else wall time
  std::size_t variant = 0;
  std::string file;  // CompileError: ShaderCompileError's fields
  int line = 0;
  std::string log;
  bool vertex = false;
  std::string message;
  std::string step;  // the child's last step ("building variant 2", ...)
  std::vector<ProbeTiming> timings;
  std::chrono::milliseconds took{0};
};

// A variant's name in messages: "per-vertex Phong", ..., "per-fragment Blinn".
std::string variant_name(std::size_t variant);

// The child's stdin: {"lighting": text|null, "deform": text|null}.
std::string probe_input(const SceneShader& shader);
SceneShader parse_probe_input(const std::string& text);  // throws std::exception
// The child's stdout, one JSON object a line: steps as it goes, then the verdict.
std::string probe_step_line(const std::string& step);
std::string probe_verdict_line(const ProbeVerdict& verdict);
// The verdict the child's output and end give (the last lines of the child).
ProbeVerdict parse_probe_output(const std::string& output);

// Runs a new child over `shader`. Blocks up to options.deadline.
ProbeVerdict run_probe(const ProbeOptions& options, const SceneShader& shader);

class Child;
// The server's side: each probe is a child of its own (nothing a shader did to a driver is
// left for the next), and the next one is started as soon as one is used, so that it makes its
// renderer and draws the lecture's programs (some 300 ms on llvmpipe) while nobody waits; the
// deadline counts from when it gets the shader. The first probe starts its child then.
// A child that fails before it gets the shader is no verdict on the shader (Unavailable); if
// it had an address-space limit, it is tried again without one, and the limit stays off (a
// GPU driver may reserve more address space than llvmpipe). Thread safe (one probe at a time).
class Prober {
 public:
  explicit Prober(ProbeOptions options);
  ~Prober();
  ProbeVerdict probe(const SceneShader& shader);

 private:
  std::mutex mutex_;  // guards the rest, and one probe at a time
  ProbeOptions options_;
  std::unique_ptr<Child> next_;
};

// Where the new program is too costly: the message, with the numbers, naming the variant
// with the highest ratio of its time to the lecture's, when that ratio is over `factor`
// (<= 0: no limit).
std::optional<std::string> too_costly(const ProbeVerdict& verdict, double factor);

}  // namespace litstream::shader
