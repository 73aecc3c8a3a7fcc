// Runs Debian's glslangValidator (glslang-tools) over shader files in a child process with a
// deadline: the GLSL front end the checker is built on. The child is killed at the deadline,
// and its memory and CPU time are capped, so that a hostile source cannot hang or exhaust the
// server through it.
#pragma once

#include <chrono>
#include <filesystem>
#include <string>
#include <vector>

namespace litstream::shader {

struct GlslangRun {
  bool started = false;  // false: glslangValidator could not be run (`output` says why)
  bool timed_out = false;
  int exit_code = -1;  // glslangValidator: 0 ok, 2 compile errors
  std::string output;  // stdout and stderr together
};

// The program's name, looked up on PATH.
inline constexpr const char* kGlslangValidator = "glslangValidator";

// Runs kGlslangValidator with `args` in `dir`.
GlslangRun run_glslang(const std::vector<std::string>& args, const std::filesystem::path& dir,
                       std::chrono::milliseconds deadline);

// The default configuration (`glslangValidator -c`) with while, do-while and non-inductive
// for loops off: GLSL ES 1.00 Appendix A's loops, which glslang then enforces.
std::string appendix_a_limits(const std::string& default_config);

}  // namespace litstream::shader
