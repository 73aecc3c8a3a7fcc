#include "shader/child_process.hpp"

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/resource.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdlib>
#include <cstring>

namespace litstream::shader {

namespace {

constexpr std::size_t kMaxOutput = std::size_t(4) << 20;

void close_fd(int& fd) {
  if (fd >= 0) ::close(fd);
  fd = -1;
}

}  // namespace

std::string find_on_path(const std::string& name) {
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

std::unique_ptr<Child> Child::spawn(const std::string& program,
                                    const std::vector<std::string>& args,
                                    const std::filesystem::path& dir, const ChildLimits& limits,
                                    bool merge_stderr, std::string& why) {
  // stdin is a socket, not a pipe: send(MSG_NOSIGNAL) to a child that has ended is an error,
  // not a SIGPIPE that would end the server.
  int in[2] = {-1, -1}, out[2] = {-1, -1}, err[2] = {-1, -1};
  const auto close_all = [&] {
    for (int* p : {in, out, err}) {
      close_fd(p[0]);
      close_fd(p[1]);
    }
  };
  if (::socketpair(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC, 0, in) != 0 ||
      ::pipe2(out, O_CLOEXEC) != 0 || ::pipe2(err, O_CLOEXEC) != 0) {
    why = std::string("cannot make the child's pipes: ") + std::strerror(errno);
    close_all();
    return nullptr;
  }
  std::vector<std::string> argv_text{std::filesystem::path(program).filename().string()};
  argv_text.insert(argv_text.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (auto& a : argv_text) argv.push_back(a.data());
  argv.push_back(nullptr);
  const std::string cwd = dir.string();
  const rlimit memory{rlim_t(limits.memory_bytes), rlim_t(limits.memory_bytes)};
  const rlimit cpu{rlim_t(limits.cpu_seconds), rlim_t(limits.cpu_seconds)};
  const int nice_by = limits.nice;
  const pid_t pid = ::fork();
  if (pid < 0) {
    why = std::string("cannot fork: ") + std::strerror(errno);
    close_all();
    return nullptr;
  }
  if (pid == 0) {
    ::prctl(PR_SET_PDEATHSIG, SIGKILL);  // the server gone, the child goes too
    ::dup2(in[1], 0);
    ::dup2(out[1], 1);
    ::dup2(merge_stderr ? out[1] : err[1], 2);
    if (memory.rlim_cur != 0) ::setrlimit(RLIMIT_AS, &memory);
    ::setrlimit(RLIMIT_CPU, &cpu);
    if (nice_by != 0) (void)!::nice(nice_by);  // lowering always works
    if (::chdir(cwd.c_str()) != 0) ::_exit(126);
    ::execv(program.c_str(), argv.data());
    ::_exit(127);
  }
  std::unique_ptr<Child> child(new Child);
  child->pid_ = pid;
  child->in_ = in[0];
  child->out_ = out[0];
  child->err_ = err[0];
  in[0] = out[0] = err[0] = -1;  // the child's now
  close_all();
  ::fcntl(child->in_, F_SETFL, ::fcntl(child->in_, F_GETFL) | O_NONBLOCK);
  return child;
}

Child::~Child() {
  if (!reaped_) {
    ::kill(pid_, SIGKILL);
    while (::waitpid(pid_, &status_, 0) < 0 && errno == EINTR) {
    }
  }
  close_fd(in_);
  close_fd(out_);
  close_fd(err_);
}

bool Child::running() {
  if (reaped_) return false;
  if (::waitpid(pid_, &status_, WNOHANG) == pid_) reaped_ = true;
  return !reaped_;
}

ChildRun Child::finish(const std::string& input, std::chrono::milliseconds deadline) {
  using Clock = std::chrono::steady_clock;
  ChildRun run;
  run.started = true;
  const auto start = Clock::now();
  const auto until = start + deadline;
  std::size_t written = 0;
  if (input.empty()) close_fd(in_);
  char buf[8192];
  while (out_ >= 0 || err_ >= 0) {
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(until - Clock::now());
    if (left.count() <= 0) {
      run.timed_out = true;
      ::kill(pid_, SIGKILL);
      break;
    }
    pollfd p[3] = {{out_, POLLIN, 0}, {err_, POLLIN, 0}, {in_, POLLOUT, 0}};
    if (::poll(p, 3, int(left.count())) <= 0) continue;  // EINTR, or the deadline: checked above
    if (p[2].revents & (POLLOUT | POLLERR | POLLHUP)) {
      const ssize_t n =
          ::send(in_, input.data() + written, input.size() - written, MSG_NOSIGNAL | MSG_DONTWAIT);
      if (n > 0) written += std::size_t(n);
      if ((n < 0 && errno != EINTR && errno != EAGAIN) || written == input.size())
        close_fd(in_);  // all of it (EOF for the child), or it reads no more
    }
    for (int i = 0; i < 2; ++i) {
      if (!(p[i].revents & (POLLIN | POLLERR | POLLHUP))) continue;
      int& fd = i == 0 ? out_ : err_;
      std::string& text = i == 0 ? run.output : run.errors;
      const ssize_t n = ::read(fd, buf, sizeof buf);
      if (n < 0 && errno == EINTR) continue;
      if (n <= 0) {
        close_fd(fd);  // the child closed its end: it has ended
        continue;
      }
      if (text.size() < kMaxOutput) text.append(buf, std::size_t(n));
    }
  }
  close_fd(in_);
  if (!reaped_) {
    while (::waitpid(pid_, &status_, 0) < 0 && errno == EINTR) {
    }
    reaped_ = true;
  }
  run.took = std::chrono::duration_cast<std::chrono::milliseconds>(Clock::now() - start);
  if (WIFEXITED(status_)) run.exit_code = WEXITSTATUS(status_);
  if (WIFSIGNALED(status_)) run.signal = WTERMSIG(status_);
  return run;
}

ChildRun run_child(const std::string& program, const std::vector<std::string>& args,
                   const std::filesystem::path& dir, const std::string& input,
                   const ChildLimits& limits, bool merge_stderr) {
  std::string why;
  auto child = Child::spawn(program, args, dir, limits, merge_stderr, why);
  if (!child) {
    ChildRun run;
    run.output = why;
    return run;
  }
  return child->finish(input, limits.deadline);
}

}  // namespace litstream::shader
