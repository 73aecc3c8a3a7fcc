// The server child process (see server_child.hpp).
#include "bench/server_child.hpp"

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <thread>

extern char** environ;

namespace litstream::bench {

ServerChild::ServerChild(const std::string& exe, const std::vector<std::string>& extra_args) {
  std::vector<std::string> args{exe, "serve", "--host", "127.0.0.1", "--port", "0"};
  args.insert(args.end(), extra_args.begin(), extra_args.end());
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);

  char path[] = "/tmp/litstream-bench-serverXXXXXX";
  const int err_fd = mkstemp(path);
  if (err_fd < 0) throw std::runtime_error("mkstemp failed");
  stderr_path_ = path;
  int fds[2];
  if (pipe(fds) != 0) {
    close(err_fd);
    throw std::runtime_error("pipe failed");
  }
  pid_ = fork();
  if (pid_ < 0) throw std::runtime_error("fork failed");
  if (pid_ == 0) {  // only async-signal-safe calls until exec
    dup2(fds[1], STDOUT_FILENO);
    dup2(err_fd, STDERR_FILENO);
    close(fds[0]);
    close(fds[1]);
    close(err_fd);
    execve(argv[0], argv.data(), environ);
    _exit(127);
  }
  close(fds[1]);
  close(err_fd);
  stdout_fd_ = fds[0];

  std::string out;
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(30);
  while (std::chrono::steady_clock::now() < deadline) {
    pollfd p{stdout_fd_, POLLIN, 0};
    if (poll(&p, 1, 100) <= 0) continue;
    char buf[256];
    const ssize_t n = read(stdout_fd_, buf, sizeof buf);
    if (n <= 0) break;
    out.append(buf, std::size_t(n));
    const std::string key = "listening on http://127.0.0.1:";
    const auto at = out.find(key);
    if (at != std::string::npos && out.find('\n', at) != std::string::npos) {
      port_ = std::uint16_t(std::stoi(out.substr(at + key.size())));
      return;
    }
  }
  stop();
  const std::string tail = stderr_tail();
  unlink(stderr_path_.c_str());
  throw std::runtime_error("the server did not print its listening line; stdout: '" + out +
                           "'; stderr: " + tail);
}

ServerChild::~ServerChild() {
  stop();
  if (stdout_fd_ >= 0) close(stdout_fd_);
  if (!stderr_path_.empty()) unlink(stderr_path_.c_str());
}

int ServerChild::stop() {
  if (pid_ <= 0) return -1;
  kill(pid_, SIGTERM);
  int status = 0;
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(3);
  while (std::chrono::steady_clock::now() < deadline) {
    if (waitpid(pid_, &status, WNOHANG) == pid_) {
      pid_ = -1;
      return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  kill(pid_, SIGKILL);
  waitpid(pid_, &status, 0);
  pid_ = -1;
  return -1;
}

double ServerChild::cpu_seconds() const {
  std::ifstream in("/proc/" + std::to_string(pid_) + "/stat");
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const auto paren = text.rfind(')');
  if (paren == std::string::npos) return 0.0;
  std::istringstream fields(text.substr(paren + 2));
  std::string f;
  unsigned long long utime = 0, stime = 0;
  // Fields after "(comm)": 3 state ... 14 utime, 15 stime.
  for (int i = 3; i <= 15 && (fields >> f); ++i) {
    if (i == 14) utime = std::stoull(f);
    if (i == 15) stime = std::stoull(f);
  }
  return double(utime + stime) / double(sysconf(_SC_CLK_TCK));
}

std::size_t ServerChild::status_field(const char* name) const {
  std::ifstream in("/proc/" + std::to_string(pid_) + "/status");
  std::string line;
  const std::size_t len = std::strlen(name);
  while (std::getline(in, line))
    if (line.compare(0, len, name) == 0 && line.size() > len && line[len] == ':')
      return std::size_t(std::strtoull(line.c_str() + len + 1, nullptr, 10));
  return 0;
}

std::size_t ServerChild::rss_kib() const { return status_field("VmRSS"); }
std::size_t ServerChild::hwm_kib() const { return status_field("VmHWM"); }

std::string ServerChild::stderr_tail(std::size_t bytes) const {
  std::ifstream in(stderr_path_);
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  return text.size() > bytes ? text.substr(text.size() - bytes) : text;
}

}  // namespace litstream::bench
