#include "shader/glslang_runner.hpp"

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <sstream>

namespace litstream::shader {

namespace {

constexpr rlim_t kChildMemory = rlim_t(512) << 20;  // address space
constexpr rlim_t kChildCpuSeconds = 10;
constexpr std::size_t kMaxOutput = std::size_t(4) << 20;

// The program's path on PATH, found before fork(): execvp() may allocate, which a child of a
// multithreaded process must not do before exec.
std::string find_on_path(const char* name) {
  const char* path = std::getenv("PATH");
  std::string dirs = path ? path : "/usr/local/bin:/usr/bin:/bin";
  std::size_t start = 0;
  while (start <= dirs.size()) {
    const std::size_t end = std::min(dirs.find(':', start), dirs.size());
    const std::string dir = dirs.substr(start, end - start);
    const std::string candidate = (dir.empty() ? "." : dir) + "/" + name;
    if (::access(candidate.c_str(), X_OK) == 0) return candidate;
    start = end + 1;
  }
  return {};
}

}  // namespace

GlslangRun run_glslang(const std::vector<std::string>& args, const std::filesystem::path& dir,
                       std::chrono::milliseconds deadline) {
  GlslangRun run;
  const std::string program = find_on_path(kGlslangValidator);
  if (program.empty()) {
    run.output = std::string(kGlslangValidator) +
                 " is not installed (Debian's package glslang-tools): the shader checker needs it";
    return run;
  }
  int pipe_fds[2];
  if (::pipe2(pipe_fds, O_CLOEXEC) != 0) {
    run.output = std::string("cannot make a pipe: ") + std::strerror(errno);
    return run;
  }
  // Everything the child needs is made before fork(): after it, only async-signal-safe calls.
  std::vector<std::string> argv_text{kGlslangValidator};
  argv_text.insert(argv_text.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (auto& a : argv_text) argv.push_back(a.data());
  argv.push_back(nullptr);
  const std::string cwd = dir.string();
  const pid_t pid = ::fork();
  if (pid < 0) {
    run.output = std::string("cannot fork: ") + std::strerror(errno);
    ::close(pipe_fds[0]);
    ::close(pipe_fds[1]);
    return run;
  }
  if (pid == 0) {
    ::dup2(pipe_fds[1], 1);
    ::dup2(pipe_fds[1], 2);
    const int null = ::open("/dev/null", O_RDONLY);
    if (null >= 0) ::dup2(null, 0);
    const rlimit memory{kChildMemory, kChildMemory};
    const rlimit cpu{kChildCpuSeconds, kChildCpuSeconds};
    ::setrlimit(RLIMIT_AS, &memory);
    ::setrlimit(RLIMIT_CPU, &cpu);
    if (::chdir(cwd.c_str()) != 0) ::_exit(126);
    ::execv(program.c_str(), argv.data());
    ::_exit(127);
  }
  ::close(pipe_fds[1]);
  run.started = true;
  const auto until = std::chrono::steady_clock::now() + deadline;
  char buf[8192];
  for (;;) {
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(
        until - std::chrono::steady_clock::now());
    if (left.count() <= 0) {
      run.timed_out = true;
      ::kill(pid, SIGKILL);
      break;
    }
    pollfd p{pipe_fds[0], POLLIN, 0};
    const int ready = ::poll(&p, 1, int(left.count()));
    if (ready < 0 && errno == EINTR) continue;
    if (ready <= 0) continue;  // the deadline is checked above
    const ssize_t n = ::read(pipe_fds[0], buf, sizeof buf);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) break;  // the child closed its end: it has ended
    if (run.output.size() < kMaxOutput) run.output.append(buf, std::size_t(n));
  }
  ::close(pipe_fds[0]);
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  if (run.timed_out) return run;
  if (WIFEXITED(status)) {
    run.exit_code = WEXITSTATUS(status);
    if (run.exit_code == 127) {
      run.started = false;
      run.output =
          std::string(kGlslangValidator) +
          " is not installed (Debian's package glslang-tools): the shader checker needs it";
    }
  } else if (WIFSIGNALED(status)) {
    run.output += "\nglslangValidator ended by signal " + std::to_string(WTERMSIG(status));
  }
  return run;
}

std::string appendix_a_limits(const std::string& default_config) {
  std::istringstream in(default_config);
  std::string out, line;
  while (std::getline(in, line)) {
    for (const char* key : {"nonInductiveForLoops", "whileLoops", "doWhileLoops"})
      if (line.rfind(std::string(key) + " ", 0) == 0) line = std::string(key) + " 0";
    out += line + "\n";
  }
  return out;
}

}  // namespace litstream::shader
