// The shader probe child (shader/probe_child.hpp) run for real, `litstream shader-probe` on
// llvmpipe: what it says of a good shader, of an expensive one (the cost check), of a source
// that passes no checker but is run here directly to show what the child is for (a local
// array of 100,000 vec4 that keeps llvmpipe busy for seconds and then exhausts its memory),
// and of a child that hangs, crashes or runs out of memory (LITSTREAM_PROBE_FAULT).
#include <gtest/gtest.h>
#include <stdlib.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <filesystem>
#include <thread>
#include <utility>
#include <vector>

#include "shader/child_process.hpp"
#include "shader/probe_child.hpp"

namespace litstream::shader {
namespace {

using namespace std::chrono_literals;
using Outcome = ProbeVerdict::Outcome;

const std::filesystem::path kSourceTree(LITSTREAM_SOURCE_DIR);

ProbeOptions options(std::chrono::milliseconds deadline = 5s) {
  ProbeOptions o;
  o.program = LITSTREAM_BINARY;
  o.shader_dir = kSourceTree / "shaders";
  o.deadline = deadline;
  return o;
}

SceneShader own_lighting(const std::string& body) {
  SceneShader s;
  s.lighting =
      "precision highp float;\nuniform vec3 uAmbientLightColor;\n"
      "vec3 lightWeighting(vec3 positionEye, vec3 normalEye) {\n" +
      body + "\n}\n";
  return s;
}

// 64 runs of a loop of transcendental functions (three rounds of them) per vertex and per
// fragment: legal (the checker lets 64 runs through) and many times the lecture's cost, in a
// sanitizer build too (whose own code adds the same to both programs' frames).
const std::string kExpensive =
    "  vec3 c = normalEye;\n"
    "  for (int i = 0; i < 64; i++) {\n"
    "    c = sin(c * 1.7 + vec3(float(i))) * cos(c.yzx * 2.3) + pow(abs(c), vec3(1.3));\n"
    "    c = normalize(c + exp(-c * c)) * inversesqrt(dot(c, c) + 1.0);\n"
    "    c = sin(c * 1.7 + vec3(float(i))) * cos(c.yzx * 2.3) + pow(abs(c), vec3(1.3));\n"
    "    c = normalize(c + exp(-c * c)) * inversesqrt(dot(c, c) + 1.0);\n"
    "    c = sin(c * 1.7 + vec3(float(i))) * cos(c.yzx * 2.3) + pow(abs(c), vec3(1.3));\n"
    "    c = normalize(c + exp(-c * c)) * inversesqrt(dot(c, c) + 1.0);\n"
    "  }\n"
    "  return uAmbientLightColor + 0.1 * c;";

// Sets an environment variable for one test (the child inherits it).
struct ScopedEnv {
  const char* name;
  ScopedEnv(const char* n, const char* value) : name(n) { ::setenv(n, value, 1); }
  ~ScopedEnv() { ::unsetenv(name); }
};

TEST(ShaderProbe, AGoodShaderIsDrawnInEveryVariantAndTimedBesideTheLectures) {
  const auto v = run_probe(options(), own_lighting("  return uAmbientLightColor;"));
  ASSERT_EQ(v.outcome, Outcome::Drawn) << v.message;
  ASSERT_EQ(v.timings.size(), kSceneVariants);
  for (std::size_t i = 0; i < kSceneVariants; ++i) {
    EXPECT_EQ(v.timings[i].variant, i);
    EXPECT_GT(v.timings[i].lecture_ms, 0.0);
    EXPECT_GT(v.timings[i].own_ms, 0.0);
  }
  EXPECT_FALSE(too_costly(v, kCostFactor)) << *too_costly(v, kCostFactor);
}

TEST(ShaderProbe, AnExpensiveShaderIsTooCostlyWithTheNumbersInTheMessage) {
  const auto v = run_probe(options(), own_lighting(kExpensive));
  ASSERT_EQ(v.outcome, Outcome::Drawn) << v.message;
  const auto costly = too_costly(v, kCostFactor);
  ASSERT_TRUE(costly);
  EXPECT_NE(costly->find("too costly: a 64x64 frame took"), std::string::npos) << *costly;
  EXPECT_NE(costly->find("at most 4x is allowed"), std::string::npos) << *costly;
  EXPECT_FALSE(too_costly(v, 0.0)) << "0: no cost check";
  EXPECT_FALSE(too_costly(v, 1000.0));
}

TEST(ShaderProbe, ADriverRefusalComesBackAsTheCompileError) {
  const auto v = run_probe(options(), own_lighting("  return undeclaredThing;"));
  ASSERT_EQ(v.outcome, Outcome::CompileError) << v.message;
  EXPECT_EQ(v.variant, 0u);
  EXPECT_TRUE(v.vertex);
  EXPECT_NE(v.log.find("undeclaredThing"), std::string::npos) << v.log;
}

TEST(ShaderProbe, AHugeLocalArrayPastTheCheckerIsKilledAtTheDeadlineNotTheServer) {
  // The checker refuses this (over 256 elements); run here as if it had not.
  const auto start = std::chrono::steady_clock::now();
  const auto v = run_probe(options(2s), own_lighting("  vec4 big[100000];\n"
                                                     "  int i = int(abs(positionEye.x) * 1000.0);\n"
                                                     "  big[i] = vec4(normalEye, 1.0);\n"
                                                     "  return big[(i * 7) % 100000].xyz;"));
  const auto took = std::chrono::steady_clock::now() - start;
  // On llvmpipe (Mesa 22) it takes seconds to draw, then runs out of the child's memory:
  // either way it is refused, within the deadline.
  EXPECT_TRUE(v.outcome == Outcome::TimedOut || v.outcome == Outcome::Crashed) << v.message;
  EXPECT_LT(took, 4s);
  if (v.outcome == Outcome::TimedOut) {
    EXPECT_NE(v.message.find("took longer than 2 s to compile and draw a 64x64 probe"),
              std::string::npos)
        << v.message;
  }
}

TEST(ShaderProbe, AHangingChildIsKilledAtTheDeadline) {
  ScopedEnv fault(kProbeFaultEnv, "hang");
  const auto start = std::chrono::steady_clock::now();
  const auto v = run_probe(options(1s), own_lighting("  return uAmbientLightColor;"));
  // Its start (the renderer, the lecture's programs: longer in a sanitizer build or on a busy
  // machine) does not count; then the 1 s.
  EXPECT_LT(std::chrono::steady_clock::now() - start, 20s);
  ASSERT_EQ(v.outcome, Outcome::TimedOut) << v.message;
  EXPECT_NE(v.message.find("took longer than 1 s"), std::string::npos) << v.message;
  EXPECT_NE(v.message.find("per-vertex Phong"), std::string::npos) << "names the step";
}

// A child that runs but is given no CPU (the server's own threads, here hogs at its priority,
// take every core) is no verdict on the shader: the server says it is busy (a 503) rather
// than refusing the student's code as too slow.
TEST(ShaderProbe, AChildStarvedOfCpuAtItsDeadlineIsBusyNotAVerdict) {
  ScopedEnv fault(kProbeFaultEnv, "spin");
  std::atomic<bool> stop{false};
  std::vector<std::thread> hogs;
  for (unsigned i = 0; i < 2 * std::max(1u, std::thread::hardware_concurrency()); ++i)
    hogs.emplace_back([&] {
      while (!stop.load(std::memory_order_relaxed)) {
      }
    });
  const auto v = run_probe(options(1s), own_lighting("  return uAmbientLightColor;"));
  stop = true;
  for (auto& h : hogs) h.join();
  ASSERT_EQ(v.outcome, Outcome::Unavailable) << v.message;
  EXPECT_NE(v.message.find("the server was too busy to try the shader in time"), std::string::npos)
      << v.message;
  EXPECT_NE(v.message.find("s for a CPU (it was "), std::string::npos) << v.message;
  EXPECT_NE(v.message.find("retry shortly"), std::string::npos) << v.message;
}

// A child's start does not count against the deadline; one that never gets ready is no
// verdict on the shader either.
TEST(ShaderProbe, AChildThatIsNeverReadyForTheShaderIsNoVerdict) {
  ScopedEnv fault(kProbeFaultEnv, "hang-start");
  auto o = options(1s);
  o.ready_limit = 1s;
  const auto v = run_probe(o, own_lighting("  return uAmbientLightColor;"));
  ASSERT_EQ(v.outcome, Outcome::Unavailable) << v.message;
  EXPECT_NE(v.message.find("not ready for the shader within 1 s (it was drawing the lecture's"),
            std::string::npos)
      << v.message;
}

// The kernel's account of a child's time: one that spins was runnable all along, one that
// sleeps only while it started.
TEST(ShaderProbe, ATimedOutChildTellsWhetherItRanOrWaited) {
  std::string why;
  for (const auto& [script, spins] :
       {std::pair{"while :; do :; done", true}, std::pair{"sleep 10", false}}) {
    SCOPED_TRACE(script);
    ChildLimits limits;
    limits.nice = 0;
    auto child = Child::spawn("/bin/sh", {"-c", script}, kSourceTree, limits, false, why);
    ASSERT_TRUE(child) << why;
    const ChildRun run = child->finish("", 1s);
    ASSERT_TRUE(run.timed_out);
    ASSERT_TRUE(run.at_deadline.known) << "no /proc/PID/task/TID/schedstat";
    // Runnable all the time (running or waiting for a CPU: however loaded the machine), or
    // only while it started.
    const auto runnable = run.at_deadline.ran + run.at_deadline.waited;
    if (spins) EXPECT_GT(runnable, 700ms);
    else EXPECT_LT(runnable, 700ms);
  }
}

TEST(ShaderProbe, ACrashingChildIsACrashNamedWithItsSignal) {
  ScopedEnv fault(kProbeFaultEnv, "crash");
  const auto v = run_probe(options(), own_lighting("  return uAmbientLightColor;"));
  ASSERT_EQ(v.outcome, Outcome::Crashed) << v.message;
  EXPECT_NE(v.message.find("crashed the GL driver"), std::string::npos) << v.message;
  EXPECT_NE(v.message.find("signal 11"), std::string::npos) << v.message;
}

TEST(ShaderProbe, AChildOutOfMemoryIsRefusedAtItsLimit) {
  if (kSanitizedBuild) GTEST_SKIP() << "a sanitizer build's probe has no memory limit";
  ScopedEnv fault(kProbeFaultEnv, "memory");
  const auto v = run_probe(options(), own_lighting("  return uAmbientLightColor;"));
  ASSERT_EQ(v.outcome, Outcome::Crashed) << v.message;
  EXPECT_NE(v.message.find("bad_alloc"), std::string::npos) << v.message;
}

TEST(ShaderProbe, TheServersProberGivesEachShaderAChildOfItsOwn) {
  // The next child is started warm after each probe: a refusal leaves nothing for the next.
  Prober prober(options());
  EXPECT_EQ(prober.probe(own_lighting("  return uAmbientLightColor;")).outcome, Outcome::Drawn);
  EXPECT_EQ(prober.probe(own_lighting("  return undeclaredThing;")).outcome, Outcome::CompileError);
  const auto again = prober.probe(own_lighting("  return uAmbientLightColor * 0.5;"));
  EXPECT_EQ(again.outcome, Outcome::Drawn) << again.message;
  EXPECT_EQ(again.timings.size(), kSceneVariants);
}

TEST(ShaderProbe, AChildThatFailsBeforeTheShaderIsNoVerdictAndTheLimitIsDropped) {
  // 48 MiB of address space is too little for a renderer: the child fails making it.
  auto tight = options();
  tight.memory_bytes = std::size_t(48) << 20;
  const auto shader = own_lighting("  return uAmbientLightColor;");
  const auto cold = run_probe(tight, shader);
  EXPECT_EQ(cold.outcome, Outcome::Unavailable) << cold.message;
  Prober prober(tight);  // tries again without the limit, and keeps it off
  const auto v = prober.probe(shader);
  EXPECT_EQ(v.outcome, Outcome::Drawn) << v.message;
  EXPECT_EQ(prober.probe(shader).outcome, Outcome::Drawn);
}

TEST(ShaderProbe, OutputWithoutAVerdictIsACrash) {
  EXPECT_EQ(parse_probe_output("").outcome, Outcome::Crashed);
  EXPECT_EQ(parse_probe_output("{\"step\":\"x\"}\nnot json\n").step, "x");
  const auto v = parse_probe_output(probe_verdict_line(ProbeVerdict{}));
  EXPECT_EQ(v.outcome, Outcome::Unavailable);
}

TEST(ShaderProbe, AMissingBinaryIsUnavailable) {
  auto o = options();
  o.program = "/nonexistent/litstream";
  EXPECT_EQ(run_probe(o, own_lighting("  return uAmbientLightColor;")).outcome,
            Outcome::Unavailable);
}

}  // namespace
}  // namespace litstream::shader
