// Runs a program in a child process with a deadline and rlimits, its stdin fed from a string
// and its stdout and stderr read back: what glslangValidator and the shader probe
// (probe_child.hpp) run under, so that a hostile source can hang, exhaust or crash only the
// child. A child may be started ahead of its input (the probe's warm child): it runs until
// the caller hands it its input, and the deadline counts from then. Everything the child
// needs is made before fork(); after it, only exec.
#pragma once

#include <sys/types.h>

#include <chrono>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "shader/task_times.hpp"

namespace litstream::shader {

struct ChildLimits {
  std::size_t memory_bytes = std::size_t(512) << 20;  // RLIMIT_AS (0: none)
  unsigned cpu_seconds = 10;                          // RLIMIT_CPU, every thread together
  std::chrono::milliseconds deadline{5000};           // wall clock, then SIGKILL
  // Added to the server's niceness: a check or probe yields to the render threads, so that
  // other rooms keep their frame rate while students apply shaders, yet still gets a share of
  // a busy server (at +10 a probe beside two busy render threads got about a twentieth of a
  // core and missed its deadline).
  int nice = 5;
};

struct ChildRun {
  bool started = false;  // false: the program could not be run (`output` says why)
  bool timed_out = false;
  int exit_code = -1;                 // when it exited
  int signal = 0;                     // when a signal ended it (SIGKILL at the deadline too)
  std::string output;                 // stdout (and stderr, when merged), at most 4 MiB
  std::string errors;                 // stderr when not merged
  std::chrono::milliseconds took{0};  // from the input handed over to the end
  // What its threads ran and waited for a CPU from the input handed over to its deadline
  // (read before it is killed there; not read when it ends by itself).
  TaskTimes at_deadline{};
};

// The program's path on PATH ("" when none): looked up before fork().
std::string find_on_path(const std::string& name);

// A started child. Not thread safe; the destructor kills and reaps one still running.
class Child {
 public:
  // Starts `program` (a path) with `args` in `dir`; its stdin waits for finish(). `merge_stderr`:
  // stderr goes into the output too. Null, with `why`, when it cannot be started.
  static std::unique_ptr<Child> spawn(const std::string& program,
                                      const std::vector<std::string>& args,
                                      const std::filesystem::path& dir, const ChildLimits& limits,
                                      bool merge_stderr, std::string& why);
  ~Child();
  Child(const Child&) = delete;
  Child& operator=(const Child&) = delete;

  // False once it has ended (it is then reaped; finish() still gives what it wrote).
  bool running();
  // Reads its output (kept for finish()) until it holds `needle` (true), or the child closed
  // its output or `limit` passed (false). For a child that says when it is ready for input.
  bool read_until(const std::string& needle, std::chrono::milliseconds limit);
  // Hands it `input` and closes its stdin, reads until it ends or `deadline` passes (then kills
  // it), and reaps it. Once.
  ChildRun finish(const std::string& input, std::chrono::milliseconds deadline);

 private:
  Child() = default;
  // Reads what `fd` has into `text` (at most kMaxOutput kept); closes it at its end.
  void read_from(int& fd, std::string& text);
  std::string out_text_, err_text_;  // read by read_until, not yet handed to finish()'s run
  pid_t pid_ = -1;
  int in_ = -1, out_ = -1, err_ = -1;  // our ends: stdin (a socket), stdout, stderr
  bool reaped_ = false;
  int status_ = 0;
};

// spawn() then finish() with limits.deadline.
ChildRun run_child(const std::string& program, const std::vector<std::string>& args,
                   const std::filesystem::path& dir, const std::string& input,
                   const ChildLimits& limits, bool merge_stderr);

}  // namespace litstream::shader
